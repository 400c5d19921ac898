<?xml version="1.0" encoding="utf-8"?>
<!-- Included by cornell.xml: the coloured walls. -->
<scene version="3.0.0">
    <bsdf type="diffuse" id="red">
        <rgb name="reflectance" value="0.63, 0.065, 0.05"/>
    </bsdf>
    <bsdf type="diffuse" id="green">
        <rgb name="reflectance" value="0.14, 0.45, 0.091"/>
    </bsdf>
</scene>
