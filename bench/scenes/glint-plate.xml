<?xml version="1.0" encoding="utf-8"?>
<!-- The glint equal-time grid's plate (bench/glint_grid.sh): a 2.8 × 2.8 plate with a glint
     conductor over a normal map, seen at 45° from 4.5 away (35° field of view), under one
     sphere light and a dim constant sky. Defaults: the real brushed-copper map
     (tests/data/normalmaps/copper_brushed_normal.png, 1024², tiling 1: ~5 texels per pixel
     at 256²), α = 0.02, a light of 0.018 rad angular radius.
       glint render bench/scenes/glint-plate.xml -D alpha=0.005 -D light_radius=0.7 -D light_radiance=20
     light_radius 0.064 / 0.18 / 0.7 at distance 3.54: 0.018 / 0.051 / 0.20 rad. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="256"/>
    <default name="alpha" value="0.02"/>
    <default name="tiling" value="1"/>
    <default name="sampler" value="independent"/>
    <default name="map" value="../../tests/data/normalmaps/copper_brushed_normal.png"/>
    <default name="light_radius" value="0.064"/>
    <default name="light_radiance" value="2000"/>
    <default name="material" value="conductor"/>
    <default name="light" value="sphere"/>
    <default name="env_scale" value="0.5"/>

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

    <!-- The plate's BSDF (-D material=conductor|dielectric): the same map, copper or glass
         (BK7, the interior below the plate, where the dielectric's light is). -->
    <bsdf type="glint" id="conductor">
        <string name="normalmap" value="$map"/>
        <float name="alpha" value="$alpha"/>
        <float name="tiling" value="$tiling"/>
        <string name="material" value="Cu"/>
    </bsdf>
    <bsdf type="glint" id="dielectric">
        <string name="normalmap" value="$map"/>
        <float name="alpha" value="$alpha"/>
        <float name="tiling" value="$tiling"/>
        <string name="int_ior" value="bk7"/>
        <string name="ext_ior" value="air"/>
    </bsdf>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="1.4"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <ref id="$material"/>
    </shape>

    <include filename="glint-plate/$light-$material.xml"/>
</scene>
