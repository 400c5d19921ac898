<?xml version="1.0" encoding="utf-8"?>
<!-- glint-plate.xml's environment map for the conductor: scenes/textures/sky.exr (a sky
     gradient and a sun ≈ 0.035 rad across, 47° high), turned about y to put the sun where the
     plate mirrors the camera. -->
<scene version="3.0.0">
    <emitter type="envmap">
        <string name="filename" value="../../../scenes/textures/sky.exr"/>
        <float name="scale" value="$env_scale"/>
        <transform name="to_world">
            <rotate y="1" angle="239.7"/>
        </transform>
    </emitter>
</scene>
