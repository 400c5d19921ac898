<?xml version="1.0" encoding="utf-8"?>
<!-- bumpmap.xml written for Mitsuba 3 (raw, to_uv, bumpmap's own scale): glint renders the
     two to the same pixels (MitsubaScenes.Mitsuba3TwinsRenderAsTheir06Files). -->
<scene version="3.0.0">
	<integrator type="path">
		<integer name="max_depth" value="4"/>
	</integrator>
	<sensor type="perspective">
		<float name="fov" value="45"/>
		<transform name="to_world">
			<lookat origin="0, 3, 3.5" target="0, 0, 0" up="0, 1, 0"/>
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
	<texture type="bitmap" id="bumps">
		<string name="filename" value="bumps.png"/>
		<boolean name="raw" value="true"/>
		<transform name="to_uv">
			<scale x="2" y="2"/>
		</transform>
	</texture>
	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="-90"/>
			<scale value="3"/>
		</transform>
		<bsdf type="bumpmap">
			<ref id="bumps"/>
			<float name="scale" value="0.1"/>
			<bsdf type="diffuse">
				<rgb name="reflectance" value="0.6, 0.6, 0.55"/>
			</bsdf>
		</bsdf>
	</shape>
	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="-60"/>
			<scale value="0.8"/>
			<translate x="0.3" y="0.6" z="-0.3"/>
		</transform>
		<bsdf type="bumpmap">
			<ref id="bumps"/>
			<float name="scale" value="0.01"/>
			<bsdf type="roughconductor">
				<string name="material" value="Au"/>
				<string name="distribution" value="ggx"/>
				<float name="alpha" value="0.15"/>
			</bsdf>
		</bsdf>
	</shape>
	<emitter type="point">
		<point name="position" x="1.5" y="3" z="2"/>
		<spectrum name="intensity" value="15"/>
	</emitter>
	<emitter type="constant">
		<rgb name="radiance" value="0.05"/>
	</emitter>
</scene>
