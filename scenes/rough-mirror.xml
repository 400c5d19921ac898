<?xml version="1.0" encoding="utf-8"?>
<!-- A rough mirror's caustic, after the paper's Fig. 10: a 0.4 m square of rough aluminium
     (roughconductor, GGX α = $alpha: 0.01 by default; try -D alpha=0.001 and 0.05) held just
     above a grey floor, tilted 12° towards a white wall, reflects a small spherical light
     (cone-sampled) onto the wall: the mirror's blurred silhouette there is the caustic. A
     dim constant emitter. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="320"/>
    <default name="height" value="240"/>
    <default name="alpha" value="0.01"/>

    <integrator type="path">
        <integer name="max_depth" value="6"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="50"/>
        <transform name="to_world">
            <lookat origin="-0.7, 1.3, 2.4" target="-0.15, 0.55, -0.8" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$height"/>
        </film>
    </sensor>

    <shape type="rectangle" id="floor">
        <transform name="to_world"> <scale value="4"/> <rotate x="1" angle="-90"/> </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.3"/>
        </bsdf>
    </shape>
    <shape type="rectangle" id="wall">
        <transform name="to_world"> <scale value="4"/> <translate z="-1.2"/> </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.75"/>
        </bsdf>
    </shape>

    <shape type="rectangle" id="mirror">
        <transform name="to_world">
            <scale value="0.2"/> <rotate x="1" angle="-90"/> <rotate x="1" angle="-12"/> <translate y="0.12"/>
        </transform>
        <bsdf type="roughconductor">
            <string name="material" value="Al"/>
            <float name="alpha" value="$alpha"/>
        </bsdf>
    </shape>

    <!-- Its reflection lights x in [-1.1, 0.15], y in [0.55, 1.35] of the wall (α = 0). -->
    <shape type="sphere" id="light">
        <point name="center" x="0.25" y="1" z="0.6"/>
        <float name="radius" value="0.02"/>
        <emitter type="area">
            <rgb name="radiance" value="2000, 1920, 1760"/>
        </emitter>
    </shape>
    <emitter type="constant">
        <rgb name="radiance" value="0.03"/>
    </emitter>
</scene>
