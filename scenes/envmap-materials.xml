<?xml version="1.0" encoding="utf-8"?>
<!-- Five spheres under an environment map (textures/sky.exr, importance sampled): smooth
     and rough gold, rough copper, glass, and a diffuse sphere with a real normal map
     (tests/data/normalmaps/water_normals.jpg, Apache-2.0). -->
<scene version="3.0.0">
    <default name="spp" value="128"/>
    <default name="res" value="320"/>

    <integrator type="path">
        <integer name="max_depth" value="12"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 2.2, 7.5" target="0, 0.5, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="200"/>
        </film>
    </sensor>

    <emitter type="envmap">
        <string name="filename" value="textures/sky.exr"/>
        <float name="scale" value="0.4"/>
    </emitter>

    <shape type="rectangle" id="ground">
        <transform name="to_world">
            <scale value="10"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.35, 0.35, 0.35"/>
        </bsdf>
    </shape>

    <shape type="sphere">
        <point name="center" x="-2.4" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="conductor">
            <string name="material" value="Au"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-1.2" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="roughconductor">
            <string name="material" value="Au"/>
            <float name="alpha" value="0.2"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="roughconductor">
            <string name="material" value="Cu"/>
            <float name="alpha_u" value="0.05"/>
            <float name="alpha_v" value="0.3"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="1.2" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="dielectric">
            <string name="int_ior" value="bk7"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="2.4" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="normalmap">
            <texture name="normalmap" type="bitmap">
                <string name="filename" value="../tests/data/normalmaps/water_normals.jpg"/>
                <boolean name="raw" value="true"/>
            </texture>
            <bsdf type="diffuse">
                <rgb name="reflectance" value="0.7, 0.7, 0.75"/>
            </bsdf>
        </bsdf>
    </shape>
</scene>
