<?xml version="1.0" encoding="utf-8"?>
<!-- The Utah teapot (tests/data/meshes/teapot.obj, ISC) in rough aluminium on a diffuse
     floor, lit by the three delta emitters: a spot light, a point light and a directional
     light (sharp shadows, no light-sampling noise). -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="320"/>

    <integrator type="path">
        <integer name="max_depth" value="6"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="38"/>
        <transform name="to_world">
            <lookat origin="0, 3.5, 8" target="0, 0.8, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="240"/>
        </film>
    </sensor>

    <shape type="obj">
        <string name="filename" value="../tests/data/meshes/teapot.obj"/>
        <transform name="to_world">
            <scale value="0.5"/>
            <rotate y="1" angle="-30"/>
        </transform>
        <bsdf type="roughconductor">
            <string name="material" value="Al"/>
            <float name="alpha" value="0.25"/>
        </bsdf>
    </shape>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="8"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.6, 0.55, 0.5"/>
        </bsdf>
    </shape>

    <emitter type="spot">
        <transform name="to_world">
            <lookat origin="-3, 5, 2" target="0, 0.5, 0"/>
        </transform>
        <rgb name="intensity" value="60, 55, 45"/>
        <float name="cutoff_angle" value="25"/>
        <float name="beam_width" value="18"/>
    </emitter>
    <emitter type="point">
        <point name="position" x="3" y="2.5" z="3"/>
        <rgb name="intensity" value="4, 6, 9"/>
    </emitter>
    <emitter type="directional">
        <vector name="direction" x="0.3" y="-1" z="-0.4"/>
        <rgb name="irradiance" value="0.3, 0.3, 0.35"/>
    </emitter>
</scene>
