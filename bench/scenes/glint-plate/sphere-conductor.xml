<?xml version="1.0" encoding="utf-8"?>
<!-- glint-plate.xml's sphere light for the conductor: 3.54 from the plate's centre, where
     the plate mirrors the camera (45° up, behind the plate), and a dim constant sky. -->
<scene version="3.0.0">
    <shape type="sphere">
        <point name="center" x="0" y="2.5" z="-2.5"/>
        <float name="radius" value="$light_radius"/>
        <emitter type="area">
            <rgb name="radiance" value="$light_radiance"/>
        </emitter>
    </shape>
    <emitter type="constant">
        <rgb name="radiance" value="0.02"/>
    </emitter>
</scene>
