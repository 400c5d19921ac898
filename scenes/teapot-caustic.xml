<?xml version="1.0" encoding="utf-8"?>
<!-- The Utah teapot (tests/data/meshes/teapot.obj, ISC; smooth_normals: the file has none)
     as a smooth copper mirror on a diffuse floor, throwing its reflection caustics onto the
     floor: a glow around the base from the body's lower half, brighter curves from the
     concave handle and spout. The light is a small sphere (-D light=sphere, the default, which
     the path tracer can reach off the mirror) or a point light of the same intensity
     (-D light=point: a delta light, whose caustic off a smooth mirror the path tracer cannot
     find); teapot-caustic/light-*.xml. A weak constant emitter. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="320"/>
    <default name="height" value="240"/>
    <default name="light" value="sphere"/>

    <integrator type="path">
        <integer name="max_depth" value="8"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="42"/>
        <transform name="to_world">
            <lookat origin="0.9, 3.3, 5.6" target="0, 0.3, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$height"/>
        </film>
    </sensor>

    <shape type="obj" id="teapot">
        <string name="filename" value="../tests/data/meshes/teapot.obj"/>
        <boolean name="smooth_normals" value="true"/>
        <transform name="to_world">
            <scale value="0.5"/>
            <rotate y="1" angle="-30"/>
        </transform>
        <bsdf type="conductor">
            <string name="material" value="Cu"/>
        </bsdf>
    </shape>

    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <scale value="12"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.6, 0.58, 0.55"/>
        </bsdf>
    </shape>

    <!-- High on the left, in front: the caustics fall on the floor in view. -->
    <include filename="teapot-caustic/light-$light.xml"/>
    <emitter type="constant">
        <rgb name="radiance" value="0.1"/>
    </emitter>
</scene>
