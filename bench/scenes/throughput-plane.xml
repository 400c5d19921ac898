<?xml version="1.0" encoding="utf-8"?>
<!-- Throughput benchmark (bench/throughput.sh): a plane filling a square frame, seen head on,
     with an 8192² glint normal map (tiling 1: the map spans the plane, so at 1024² a pixel
     is ~8 texels across, ~62 texels in area; the paper's Fig. 12 set-up) under one point
     light, nothing else. Defaults: 1024², 50 spp, scratches:8192:seed=3, alpha 0 (smooth).
       glint render bench/scenes/throughput-plane.xml -D alpha=0.005 -o out/t.exr
       glint render bench/scenes/throughput-plane.xml -D map=bumps:8192 -D res=256 -D spp=4
       glint render bench/scenes/throughput-plane.xml -D material=dielectric -D light_z=-2.2
     The first use of an 8k map generates it into normalmaps/cache (~30 s + writing). -->
<scene version="3.0.0">
    <default name="res" value="1024"/>
    <default name="spp" value="50"/>
    <default name="map" value="scratches:8192:seed=3"/>
    <default name="alpha" value="0"/>
    <!-- conductor (aluminium, the light in front) or dielectric (BK7, the paper's Fig. 12
         kind: the light behind the plane, seen through it) -->
    <default name="material" value="conductor"/>
    <default name="light_z" value="2.2"/>

    <!-- direct lighting only: the plane sees nothing but the light -->
    <integrator type="path">
        <integer name="max_depth" value="2"/>
    </integrator>

    <!-- the rectangle is [-1, 1]² in z = 0; at distance 2.7 a 40° field of view sees
         [-0.983, 0.983]², so the plane fills the frame with a small margin -->
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 0, 2.7" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
        </film>
    </sensor>

    <bsdf type="glint" id="conductor">
        <string name="normalmap" value="$map"/>
        <float name="tiling" value="1"/>
        <float name="alpha" value="$alpha"/>
        <string name="material" value="Al"/>
    </bsdf>
    <bsdf type="glint" id="dielectric">
        <string name="normalmap" value="$map"/>
        <float name="tiling" value="1"/>
        <float name="alpha" value="$alpha"/>
        <string name="int_ior" value="bk7"/>
        <string name="ext_ior" value="air"/>
    </bsdf>
    <shape type="rectangle">
        <ref id="$material"/>
    </shape>

    <!-- off axis: a flat mirror would show it at (0.44, 0.44) on the plane; the map's
         slopes spread its glints over much of the frame -->
    <emitter type="point">
        <point name="position" x="0.8" y="0.8" z="$light_z"/>
        <rgb name="intensity" value="20, 20, 20"/>
    </emitter>
</scene>
