<?xml version="1.0" encoding="utf-8"?>
<!-- Brushed metal: an aluminium plate (meshes/plate.obj, uvs in [0,4]², so the map tiles 4×)
     with a glint BSDF over a generated 2048² brushed map (generated into normalmaps/cache
     on first use) and anisotropic microfacet roughness, under a small spherical light and
     a weak constant emitter. The brushing direction is along the map's x (u): the brushed
     generator's correlation length is along x and its slopes vary mostly across it (y),
     so the highlight stretches across the brushing. alpha_u/alpha_v are the roughness
     along u/v. `glint render scenes/brushed-plate.xml` (glints) vs `--glints off`.
     Defaults: 256², 8 spp (4.0 s on 2 cores in one run). -->
<scene version="3.0.0">
    <default name="spp" value="8"/>
    <default name="res" value="256"/>
    <default name="map" value="brushed:2048:seed=2"/>
    <default name="alpha_u" value="0.002"/>
    <default name="alpha_v" value="0.01"/>

    <integrator type="path">
        <integer name="max_depth" value="3"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="35"/>
        <transform name="to_world">
            <lookat origin="0, 3.2, 3.2" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
        </film>
    </sensor>

    <shape type="obj">
        <string name="filename" value="meshes/plate.obj"/>
        <bsdf type="glint">
            <string name="normalmap" value="$map"/>
            <float name="tiling" value="1"/>
            <float name="alpha_u" value="$alpha_u"/>
            <float name="alpha_v" value="$alpha_v"/>
            <string name="material" value="Al"/>
        </bsdf>
    </shape>

    <shape type="sphere">
        <point name="center" x="0" y="2.5" z="-2.5"/>
        <float name="radius" value="0.08"/>
        <emitter type="area">
            <rgb name="radiance" value="50, 50, 50"/>
        </emitter>
    </shape>

    <emitter type="constant">
        <rgb name="radiance" value="0.04"/>
    </emitter>
</scene>
