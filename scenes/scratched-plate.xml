<?xml version="1.0" encoding="utf-8"?>
<!-- Scratched metal, the scene that tools/run.sh renders by default (tools/main-job.sh):
     an aluminium plate with an 8192² generated scratch map (glint BSDF; generated into
     normalmaps/cache on first use, a few seconds) under a small spherical light. At 256² a
     pixel covers ~30 texels across: the footprint is subsampled on a random lattice
     (docs/scene-format.md, "Large footprints").
     `glint render scenes/scratched-plate.xml` (glints) vs `--glints off` (plain normal
     mapping, the baseline); -D map=scratches:2048:seed=3 for a quick look. -->
<scene version="3.0.0">
    <default name="spp" value="16"/>
    <default name="res" value="256"/>
    <default name="map" value="scratches:8192:seed=3"/>
    <default name="alpha" value="0.002"/>
    <!-- the light: 0.0014 rad seen from the plate, smaller than the microfacet lobe, where a
         plain path tracer's BSDF sampling rarely finds it; -D light_radius=0.05
         -D light_radiance=2000 is the same power from a light wider than the lobe -->
    <default name="light_radius" value="0.005"/>
    <default name="light_radiance" value="200000"/>

    <integrator type="path">
        <integer name="max_depth" value="4"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="35"/>
        <transform name="to_world">
            <lookat origin="0, 3.2, 3.2" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="stratified">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
        </film>
    </sensor>

    <shape type="rectangle">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="glint">
            <string name="normalmap" value="$map"/>
            <float name="tiling" value="1"/>
            <float name="alpha" value="$alpha"/>
            <string name="material" value="Al"/>
        </bsdf>
    </shape>

    <shape type="sphere">
        <point name="center" x="0" y="2.5" z="-2.5"/>
        <float name="radius" value="$light_radius"/>
        <emitter type="area">
            <rgb name="radiance" value="$light_radiance"/>
        </emitter>
    </shape>

    <emitter type="constant">
        <rgb name="radiance" value="0.01"/>
    </emitter>
</scene>
