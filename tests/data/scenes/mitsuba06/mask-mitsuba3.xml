<?xml version="1.0" encoding="utf-8"?>
<!-- mask.xml written for Mitsuba 3, twosided around mask as Mitsuba 3 scenes have it:
     glint renders the two to the same pixels (MitsubaScenes.Mitsuba3TwinsRenderAsTheir06Files). -->
<scene version="3.0.0">
	<integrator type="path">
		<integer name="max_depth" value="12"/>
	</integrator>
	<sensor type="perspective">
		<float name="fov" value="50"/>
		<transform name="to_world">
			<lookat origin="0, 3, 4" target="0, 0.3, 0" up="0, 1, 0"/>
		</transform>
		<sampler type="independent">
			<integer name="sample_count" value="64"/>
		</sampler>
		<film type="hdrfilm">
			<integer name="width" value="80"/>
			<integer name="height" value="60"/>
			<rfilter type="box"/>
		</film>
	</sensor>
	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="-90"/>
			<scale value="3"/>
		</transform>
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.7, 0.7, 0.65"/>
		</bsdf>
	</shape>
	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="-90"/>
			<rotate y="1" angle="20"/>
			<scale value="0.9"/>
			<translate y="1.1"/>
		</transform>
		<bsdf type="twosided">
			<bsdf type="mask">
				<texture type="checkerboard" name="opacity">
					<rgb name="color0" value="1"/>
					<rgb name="color1" value="0"/>
					<transform name="to_uv">
						<scale x="3" y="3"/>
					</transform>
				</texture>
				<bsdf type="diffuse">
					<rgb name="reflectance" value="0.0331047666, 0.318546778, 0.0196066485"/>
				</bsdf>
			</bsdf>
		</bsdf>
	</shape>
	<shape type="rectangle">
		<transform name="to_world">
			<scale x="0.6" y="0.5"/>
			<translate x="0.8" y="0.5" z="1.2"/>
		</transform>
		<bsdf type="twosided">
			<bsdf type="mask">
				<float name="opacity" value="0.4"/>
				<bsdf type="diffuse">
					<rgb name="reflectance" value="0.8, 0.1, 0.1"/>
				</bsdf>
			</bsdf>
		</bsdf>
	</shape>
	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="90"/>
			<scale value="0.5"/>
			<translate y="2.6"/>
		</transform>
		<emitter type="area">
			<rgb name="radiance" value="12"/>
		</emitter>
	</shape>
	<emitter type="constant">
		<rgb name="radiance" value="0.1"/>
	</emitter>
</scene>
