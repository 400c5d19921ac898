<?xml version="1.0" encoding="utf-8"?>
<!-- Hammered glass (after the paper's Fig. 12): a window pane, a single glass interface
     (BK7, the interior behind it) with a generated 2048² `bumps` map, in front of a small
     spherical light and a dim diffuse wall. The light is seen through the glass as glints of
     refraction (the front reflects only the dim constant sky). Smooth (α = 0) by default;
     -D alpha=0.005 for the rough variant; -D map=bumps:8192:seed=5:strength=0.35:feature=512
     for an 8k map (the same coarse dimples plus finer octaves, which split the light into
     many fainter glints; ~35 s on 2 cores, mostly loading the 750 MB map). Defaults: ~9 s on
     2 cores. `--glints off` is the plain normal-mapped baseline (a smooth or slope-translated
     GGX interface per point). -->
<scene version="3.0.0">
    <default name="spp" value="16"/>
    <default name="res" value="256"/>
    <default name="map" value="bumps:2048:seed=5:strength=0.35:feature=128"/>
    <default name="alpha" value="0"/><default name="ls" value="1"/>

    <integrator type="path">
        <integer name="max_depth" value="4"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 0.4, 3.2" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <rfilter type="gaussian"/>
        </film>
    </sensor>

    <!-- The pane: z = 0, facing the camera (+z), 3 x 3, the map tiled twice. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="1.5"/>
        </transform>
        <bsdf type="glint">
            <string name="normalmap" value="$map"/>
            <float name="tiling" value="2"/>
            <float name="alpha" value="$alpha"/><float name="lattice_sigma" value="$ls"/>
            <string name="int_ior" value="bk7"/>
            <string name="ext_ior" value="air"/>
        </bsdf>
    </shape>

    <!-- Behind the pane: the light, slightly off-axis, and a wall. -->
    <shape type="sphere">
        <point name="center" x="0.25" y="0.2" z="-2.5"/>
        <float name="radius" value="0.06"/>
        <emitter type="area">
            <rgb name="radiance" value="1500, 1400, 1200"/>
        </emitter>
    </shape>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="6"/>
            <translate z="-4"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.4, 0.4, 0.45"/>
        </bsdf>
    </shape>

    <emitter type="constant">
        <rgb name="radiance" value="0.02"/>
    </emitter>
</scene>
