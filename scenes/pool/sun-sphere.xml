<?xml version="1.0" encoding="utf-8"?>
<!-- pool.xml's sun as a sphere 1000 m away of 1° angular radius (radius 1000·sin 1°), its
     radiance E / (π sin² 1°) for the irradiance E = 3 of pool/sun-directional.xml. -->
<scene version="3.0.0">
    <shape type="sphere" id="sun">
        <point name="center" x="-304.06" y="868.74" z="390.94"/>
        <float name="radius" value="17.45"/>
        <emitter type="area">
            <rgb name="radiance" value="3281, 3135, 2937"/>
        </emitter>
    </shape>
</scene>
