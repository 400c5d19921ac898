<?xml version="1.0" encoding="utf-8"?>
<!-- Metal on a table under a small spherical light (cone-sampled), after the paper's Fig. 7
     (top): a smooth gold vase and a rough silver one (GGX α = 0.05), both `lathe` shells, and
     a smooth silver napkin ring (an open `cylinder`) with the cardioid caustic inside it.
     Every caster is a `twosided` conductor (the insides are seen through the openings). The
     light stands low on the left, so the reflection caustics fall on the table to the left of
     the casters, in view. A weak constant emitter lights the shadows. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="320"/>
    <default name="height" value="240"/>

    <integrator type="path">
        <integer name="max_depth" value="8"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0.1, 1.8, 1.75" target="0.1, 0.1, -0.02" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$height"/>
        </film>
    </sensor>

    <shape type="rectangle" id="table">
        <transform name="to_world"> <scale value="4"/> <rotate x="1" angle="-90"/> </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.6, 0.56, 0.5"/>
        </bsdf>
    </shape>

    <!-- Profiles in (r, z), z up: rotate x -90 stands them on the table (+z to +y). -->
    <shape type="lathe" id="gold-vase">
        <string name="profile" value="0.09 0, 0.15 0.06, 0.18 0.17, 0.14 0.3, 0.07 0.4, 0.06 0.47, 0.09 0.52"/>
        <transform name="to_world"> <rotate x="1" angle="-90"/> <translate x="0.2" z="-0.35"/> </transform>
        <bsdf type="twosided">
            <bsdf type="conductor">
                <string name="material" value="Au"/>
            </bsdf>
        </bsdf>
    </shape>
    <shape type="lathe" id="silver-vase">
        <string name="profile" value="0.07 0, 0.1 0.1, 0.09 0.25, 0.05 0.42, 0.06 0.55, 0.1 0.62"/>
        <transform name="to_world"> <rotate x="1" angle="-90"/> <translate x="0.55" z="0.1"/> </transform>
        <bsdf type="twosided">
            <bsdf type="roughconductor">
                <string name="material" value="Ag"/>
                <float name="alpha" value="0.05"/>
            </bsdf>
        </bsdf>
    </shape>
    <shape type="cylinder" id="napkin-ring">
        <point name="p0" x="-0.25" y="0" z="0.3"/>
        <point name="p1" x="-0.25" y="0.08" z="0.3"/>
        <float name="radius" value="0.14"/>
        <bsdf type="twosided">
            <bsdf type="conductor">
                <string name="material" value="Ag"/>
            </bsdf>
        </bsdf>
    </shape>

    <shape type="sphere" id="light">
        <point name="center" x="-2.3" y="1.35" z="0.45"/>
        <float name="radius" value="0.1"/>
        <emitter type="area">
            <rgb name="radiance" value="330, 305, 265"/>
        </emitter>
    </shape>
    <emitter type="constant">
        <rgb name="radiance" value="0.05"/>
    </emitter>
</scene>
