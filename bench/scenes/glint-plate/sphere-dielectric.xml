<?xml version="1.0" encoding="utf-8"?>
<!-- glint-plate.xml's sphere light for the dielectric: 3.54 below the plate's centre, where
     the camera ray through it refracts to (BK7: 28.1° from the normal, 45° incidence), and
     a dim constant sky above. -->
<scene version="3.0.0">
    <shape type="sphere">
        <point name="center" x="0" y="-3.12" z="-1.67"/>
        <float name="radius" value="$light_radius"/>
        <emitter type="area">
            <rgb name="radiance" value="$light_radiance"/>
        </emitter>
    </shape>
    <emitter type="constant">
        <rgb name="radiance" value="0.02"/>
    </emitter>
</scene>
