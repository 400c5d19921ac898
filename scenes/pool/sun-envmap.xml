<?xml version="1.0" encoding="utf-8"?>
<!-- pool.xml's sun as the 3 × 3-texel sun of textures/sky.exr (46° high, ≈ 4° across), scaled
     to the irradiance E ≈ 3 of pool/sun-directional.xml and turned about y to its azimuth, with
     that map's sky. Caustic NEE takes the sun's texels (snee_env_fraction), the path tracer
     the rest of the map. -->
<scene version="3.0.0">
    <emitter type="envmap">
        <string name="filename" value="../textures/sky.exr"/>
        <float name="scale" value="0.215"/>
        <transform name="to_world">
            <rotate y="1" angle="23.3"/>
        </transform>
    </emitter>
</scene>
