-D kind=flakes
<scene version="3.0.0">
    <shape type="sphere">
        <point name="center" x="0" y="0" z="0"/><float name="radius" value="1"/>
        <bsdf type="glint"><string name="normalmap" value="$kind:64:seed=2"/></bsdf>
    </shape>
    <emitter type="envmap"><string name="filename" value="map.png"/><float name="scale" value="2"/></emitter>
</scene>
