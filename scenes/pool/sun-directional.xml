<?xml version="1.0" encoding="utf-8"?>
<!-- pool.xml's sun as a delta light: the irradiance of pool/sun-sphere.xml. -->
<scene version="3.0.0">
    <emitter type="directional">
        <vector name="direction" x="0.35" y="-1" z="-0.45"/>
        <rgb name="irradiance" value="3.14, 3.0, 2.81"/>
    </emitter>
</scene>
