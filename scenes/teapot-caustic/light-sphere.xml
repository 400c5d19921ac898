<?xml version="1.0" encoding="utf-8"?>
<!-- teapot-caustic.xml's light: a sphere of radius 0.04, radiance L; from afar the point
     light of intensity L·π·0.04² (teapot-caustic/light-point.xml). -->
<scene version="3.0.0">
    <shape type="sphere" id="light">
        <point name="center" x="-2" y="3" z="1.6"/>
        <float name="radius" value="0.04"/>
        <emitter type="area">
            <rgb name="radiance" value="3000, 2850, 2600"/>
        </emitter>
    </shape>
</scene>
