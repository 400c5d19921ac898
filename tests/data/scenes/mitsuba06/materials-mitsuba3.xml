<!-- materials.xml written by hand for Mitsuba 3: the scene glint must read the 0.6 file as. -->
<scene version="3.0.0">
	<integrator type="path">
		<integer name="max_depth" value="2"/>
	</integrator>

	<sensor type="perspective">
		<float name="fov" value="40"/>
		<string name="fov_axis" value="x"/>
		<float name="near_clip" value="0.01"/>
		<transform name="to_world">
			<lookat origin="0, 1.5, 5" target="0, 0.3, 0" up="0, 1, 0"/>
		</transform>
		<sampler type="ldsampler">
			<integer name="sample_count" value="16"/>
		</sampler>
		<film type="hdrfilm">
			<integer name="width" value="48"/>
			<integer name="height" value="32"/>
			<rfilter type="gaussian"/>
		</film>
	</sensor>

	<bsdf type="diffuse" id="floor">
		<rgb name="reflectance" value="0.434153636, 0.434153636, 0.3515326"/>
	</bsdf>
	<bsdf type="roughconductor" id="rough">
		<string name="distribution" value="ggx"/>
		<string name="material" value="Cu"/>
		<float name="alpha" value="0.2"/>
	</bsdf>
	<bsdf type="dielectric" id="glass">
		<string name="int_ior" value="bk7"/>
		<float name="ext_ior" value="1.0"/>
	</bsdf>
	<bsdf type="conductor" id="mirror">
		<string name="material" value="Ag"/>
	</bsdf>

	<shape type="rectangle">
		<transform name="to_world">
			<scale value="4"/>
			<rotate x="1" angle="-90"/>
		</transform>
		<ref id="floor"/>
	</shape>
	<shape type="sphere">
		<point name="center" x="-1.1" y="0.5" z="0"/>
		<float name="radius" value="0.5"/>
		<ref id="rough"/>
	</shape>
	<shape type="sphere">
		<point name="center" x="0" y="0.5" z="0"/>
		<float name="radius" value="0.5"/>
		<ref id="glass"/>
	</shape>
	<shape type="sphere">
		<point name="center" x="1.1" y="0.5" z="0"/>
		<float name="radius" value="0.5"/>
		<ref id="mirror"/>
	</shape>
	<shape type="sphere">
		<point name="center" x="0" y="4" z="2"/>
		<float name="radius" value="0.5"/>
		<emitter type="area">
			<rgb name="radiance" value="20"/>
		</emitter>
	</shape>
	<emitter type="constant">
		<rgb name="radiance" value="0.0331047666"/>
	</emitter>
</scene>
