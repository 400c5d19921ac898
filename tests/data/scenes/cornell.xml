<?xml version="1.0" encoding="utf-8"?>
<!-- A Cornell-box-like scene for the parser tests (values checked in test_scene_parser.cpp). -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="256"/>
    <default name="wall" value="0.725, 0.71, 0.68"/>

    <include filename="cornell_materials.xml"/>

    <integrator type="path">
        <integer name="max_depth" value="8"/>
        <integer name="rr_depth" value="4"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="39.3077"/>
        <string name="fov_axis" value="y"/>
        <float name="near_clip" value="0.1"/>
        <float name="far_clip" value="100"/>
        <transform name="to_world">
            <lookat origin="0, 1, 6.8" target="0, 1, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="stratified">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <bsdf type="diffuse" id="white">
        <rgb name="reflectance" value="$wall"/>
    </bsdf>

    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <scale value="1"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <ref id="white"/>
    </shape>

    <shape type="rectangle" id="left">
        <transform name="to_world">
            <rotate y="1" angle="90"/>
            <translate x="-1" y="1"/>
        </transform>
        <ref id="red"/>
    </shape>

    <shape type="rectangle" id="right">
        <transform name="to_world">
            <rotate y="1" angle="-90"/>
            <translate x="1" y="1"/>
        </transform>
        <ref id="green"/>
    </shape>

    <shape type="cube" id="box">
        <transform name="to_world">
            <scale x="0.3" y="0.6" z="0.3"/>
            <rotate y="1" angle="30"/>
            <translate x="0.3" y="0.6" z="-0.2"/>
        </transform>
        <bsdf type="twosided">
            <bsdf type="roughconductor">
                <string name="material" value="Au"/>
                <float name="alpha" value="0.05"/>
            </bsdf>
        </bsdf>
    </shape>

    <shape type="sphere" id="ball">
        <point name="center" x="-0.4" y="0.3" z="0.3"/>
        <float name="radius" value="0.3"/>
        <bsdf type="dielectric">
            <string name="int_ior" value="bk7"/>
            <float name="ext_ior" value="1.0"/>
        </bsdf>
    </shape>

    <shape type="rectangle" id="light">
        <transform name="to_world">
            <scale x="0.25" y="0.25" z="1"/>
            <rotate x="1" angle="90"/>
            <translate y="1.98"/>
        </transform>
        <ref id="white"/>
        <emitter type="area">
            <rgb name="radiance" value="17, 12, 4"/>
        </emitter>
    </shape>

    <shape type="obj" id="mesh">
        <string name="filename" value="tri.obj"/>
        <boolean name="flip_normals" value="true"/>
        <bsdf type="normalmap">
            <texture name="normalmap" type="bitmap">
                <string name="filename" value="../normalmaps/copper_brushed_normal.png"/>
                <boolean name="raw" value="true"/>
            </texture>
            <bsdf type="diffuse">
                <spectrum name="reflectance" value="0.25"/>
            </bsdf>
        </bsdf>
    </shape>

    <emitter type="constant">
        <rgb name="radiance" value="0.1"/>
    </emitter>
</scene>
