<?xml version="1.0" encoding="utf-8"?>
<!-- A Mitsuba 0.6 checkerboard floor with uscale, vscale and uoffset, a textured sphere
     with the default checkerboard, under a constant environment (direct lighting). -->
<scene version="0.6.0">
	<integrator type="direct"/>
	<sensor type="perspective">
		<float name="fov" value="45"/>
		<transform name="toWorld">
			<lookAt origin="0, 2.5, 4" target="0, 0, 0" up="0, 1, 0"/>
		</transform>
		<sampler type="independent">
			<integer name="sampleCount" value="64"/>
		</sampler>
		<film type="hdrfilm">
			<integer name="width" value="80"/>
			<integer name="height" value="60"/>
			<rfilter type="box"/>
		</film>
	</sensor>
	<shape type="rectangle">
		<transform name="toWorld">
			<rotate x="1" angle="-90"/>
			<scale value="3"/>
		</transform>
		<bsdf type="diffuse">
			<texture type="checkerboard" name="reflectance">
				<srgb name="color0" value="0.9, 0.85, 0.7"/>
				<rgb name="color1" value="0.05, 0.1, 0.3"/>
				<float name="uscale" value="4"/>
				<float name="vscale" value="3"/>
				<float name="uoffset" value="0.1"/>
			</texture>
		</bsdf>
	</shape>
	<shape type="sphere">
		<point name="center" x="0" y="0.6" z="0"/>
		<float name="radius" value="0.6"/>
		<bsdf type="diffuse">
			<texture type="checkerboard" name="reflectance">
				<float name="uscale" value="8"/>
				<float name="vscale" value="4"/>
			</texture>
		</bsdf>
	</shape>
	<emitter type="constant">
		<rgb name="radiance" value="1"/>
	</emitter>
</scene>
