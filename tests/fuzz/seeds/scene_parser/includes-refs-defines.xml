-D alpha=0.02
-D res=16
<scene version="3.0.0">
    <default name="res" value="32"/>
    <default name="spp" value="4"/>
    <include filename="inc/outer.xml"/>
    <include filename="inc/defaults.xml"/>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 2, 4" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/><integer name="height" value="$res"/>
            <rfilter type="gaussian"/>
        </film>
    </sensor>
    <shape type="obj">
        <string name="filename" value="tri.obj"/>
        <transform name="to_world">
            <translate x="1" y="0" z="-1"/><rotate y="1" angle="30"/><scale value="0.5, 2, 1"/>
            <matrix value="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/>
        </transform>
        <ref id="metal"/>
    </shape>
    <shape type="rectangle">
        <bsdf type="glint">
            <string name="normalmap" value="map.png"/>
            <float name="alpha" value="$alpha"/>
        </bsdf>
        <emitter type="area"><rgb name="radiance" value="1, 2, 3"/></emitter>
    </shape>
    <emitter type="point"><point name="position" x="0" y="3" z="0"/><rgb name="intensity" value="10"/></emitter>
</scene>
