<?xml version="1.0" encoding="utf-8"?>
<!-- The Cornell box with the boxes replaced by a glass sphere (dielectric, BK7) and a
     rough gold sphere (roughconductor, GGX): caustics, refraction, glossy reflection. The
     light is a small sphere (cone-sampled). -->
<scene version="3.0.0">
    <default name="spp" value="256"/>
    <default name="res" value="256"/>

    <integrator type="path">
        <integer name="max_depth" value="16"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="39.3077"/>
        <transform name="to_world">
            <lookat origin="0, 0, 3.9" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="stratified">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
        </film>
    </sensor>

    <bsdf type="diffuse" id="white">
        <rgb name="reflectance" value="0.885809, 0.698859, 0.666422"/>
    </bsdf>
    <bsdf type="diffuse" id="green">
        <rgb name="reflectance" value="0.105421, 0.37798, 0.076425"/>
    </bsdf>
    <bsdf type="diffuse" id="red">
        <rgb name="reflectance" value="0.570068, 0.0430135, 0.0443706"/>
    </bsdf>

    <shape type="sphere" id="light">
        <point name="center" x="0" y="0.8" z="0"/>
        <float name="radius" value="0.08"/>
        <emitter type="area">
            <rgb name="radiance" value="120, 95, 60"/>
        </emitter>
    </shape>

    <shape type="rectangle" id="floor">
        <transform name="to_world"> <rotate x="1" angle="-90"/> <translate y="-1"/> </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle" id="ceiling">
        <transform name="to_world"> <rotate x="1" angle="90"/> <translate y="1"/> </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle" id="back">
        <transform name="to_world"> <translate z="-1"/> </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle" id="green-wall">
        <transform name="to_world"> <rotate y="1" angle="-90"/> <translate x="1"/> </transform>
        <ref id="green"/>
    </shape>
    <shape type="rectangle" id="red-wall">
        <transform name="to_world"> <rotate y="1" angle="90"/> <translate x="-1"/> </transform>
        <ref id="red"/>
    </shape>

    <shape type="sphere" id="glass">
        <point name="center" x="0.4" y="-0.65" z="0.35"/>
        <float name="radius" value="0.35"/>
        <bsdf type="dielectric">
            <string name="int_ior" value="bk7"/>
            <string name="ext_ior" value="air"/>
        </bsdf>
    </shape>
    <shape type="sphere" id="gold">
        <point name="center" x="-0.4" y="-0.6" z="-0.3"/>
        <float name="radius" value="0.4"/>
        <bsdf type="roughconductor">
            <string name="material" value="Au"/>
            <float name="alpha" value="0.15"/>
        </bsdf>
    </shape>
</scene>
