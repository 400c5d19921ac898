<?xml version="1.0" encoding="utf-8"?>
<!-- teapot-caustic.xml's light as a delta light: the intensity of teapot-caustic/light-sphere.xml. -->
<scene version="3.0.0">
    <emitter type="point">
        <point name="position" x="-2" y="3" z="1.6"/>
        <rgb name="intensity" value="15.08, 14.33, 13.07"/>
    </emitter>
</scene>
