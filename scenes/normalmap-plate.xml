<?xml version="1.0" encoding="utf-8"?>
<!-- A normal-mapped mirror plate under a small spherical light: the plain path tracer's
     hard case that the glint materials are made for (the scene to compare against Mitsuba 0.6
     and pbrt-v4 renders of normal-mapped mirrors). The map is a real brushed-copper normal map
     (tests/data/normalmaps/copper_brushed_normal.png, BSD-3-Clause), tiled 4 times. -->
<scene version="3.0.0">
    <default name="sampler" value="independent"/>
    <default name="spp" value="64"/>
    <default name="res" value="256"/>
    <default name="map" value="../tests/data/normalmaps/copper_brushed_normal.png"/>

    <integrator type="path">
        <integer name="max_depth" value="8"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="35"/>
        <transform name="to_world">
            <lookat origin="0, 3.2, 3.2" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="$sampler">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
        </film>
    </sensor>

    <shape type="obj">
        <string name="filename" value="meshes/plate.obj"/>
        <bsdf type="normalmap">
            <texture name="normalmap" type="bitmap">
                <string name="filename" value="$map"/>
                <boolean name="raw" value="true"/>
            </texture>
            <bsdf type="conductor">
                <string name="material" value="Cu"/>
            </bsdf>
        </bsdf>
    </shape>

    <shape type="sphere">
        <point name="center" x="0" y="2.5" z="-2.5"/>
        <float name="radius" value="0.1"/>
        <emitter type="area">
            <rgb name="radiance" value="400, 400, 400"/>
        </emitter>
    </shape>

    <emitter type="constant">
        <rgb name="radiance" value="0.02"/>
    </emitter>
</scene>
