<?xml version="1.0" encoding="utf-8"?>
<!-- glint-plate.xml's environment map for the dielectric: scenes/textures/sky.exr turned to
     put its sun below the plate, where the camera ray through the plate's centre refracts to
     (62° below the horizon, the sky's gradient upside down around it). -->
<scene version="3.0.0">
    <emitter type="envmap">
        <string name="filename" value="../../../scenes/textures/sky.exr"/>
        <float name="scale" value="$env_scale"/>
        <transform name="to_world">
            <rotate y="1" angle="239.7"/>
            <rotate x="1" angle="-109"/>
        </transform>
    </emitter>
</scene>
