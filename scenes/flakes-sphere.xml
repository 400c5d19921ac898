<?xml version="1.0" encoding="utf-8"?>
<!-- Metallic flake paint: a sphere with a glint BSDF over a generated 2048² flakes map
     (Voronoi cells of 8 texels, one random normal each; generated into normalmaps/cache on
     first use), tinted by a coloured conductor (eta/k), on a diffuse floor under a point
     light and the environment map textures/sky.exr. The sphere's uv is (φ/2π, θ/π), so
     the map tiles `tiling` times per unit uv (flakes are stretched ~2× along φ, squeezed
     near the poles). `glint render scenes/flakes-sphere.xml` (glints) vs `--glints off`
     (plain normal mapping, the baseline). Defaults: 256², 16 spp (4.4 s on 2 cores in one run). -->
<scene version="3.0.0">
    <default name="spp" value="16"/>
    <default name="res" value="256"/>
    <default name="map" value="flakes:2048:seed=4:strength=0.2:feature=8"/>
    <default name="alpha" value="0.005"/>

    <integrator type="path">
        <integer name="max_depth" value="3"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="30"/>
        <transform name="to_world">
            <lookat origin="0, 1.6, 4.2" target="0, 0.55, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
        </film>
    </sensor>

    <shape type="sphere">
        <point name="center" x="0" y="0.6" z="0"/>
        <float name="radius" value="0.6"/>
        <bsdf type="glint">
            <string name="normalmap" value="$map"/>
            <float name="tiling" value="4"/>
            <float name="alpha" value="$alpha"/>
            <!-- a blue-violet metallic tint -->
            <rgb name="eta" value="1.2, 0.9, 0.45"/>
            <rgb name="k" value="3.0, 3.4, 4.2"/>
        </bsdf>
    </shape>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="6"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.4, 0.4, 0.4"/>
        </bsdf>
    </shape>

    <emitter type="point">
        <point name="position" x="2.0" y="3.0" z="2.5"/>
        <rgb name="intensity" value="12, 12, 12"/>
    </emitter>

    <emitter type="envmap">
        <string name="filename" value="textures/sky.exr"/>
        <float name="scale" value="0.3"/>
    </emitter>
</scene>
