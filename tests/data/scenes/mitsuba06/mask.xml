<?xml version="1.0" encoding="utf-8"?>
<!-- Mitsuba 0.6 masks: a leaf-like plate cut by a checkerboard opacity between an area
     light and the floor (its light falls through the holes), and a pane of constant
     opacity 0.4 in front of the camera; path tracing. -->
<scene version="0.6.0">
	<integrator type="path">
		<integer name="maxDepth" value="12"/>
	</integrator>
	<sensor type="perspective">
		<float name="fov" value="50"/>
		<transform name="toWorld">
			<lookAt origin="0, 3, 4" target="0, 0.3, 0" up="0, 1, 0"/>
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
			<rgb name="reflectance" value="0.7, 0.7, 0.65"/>
		</bsdf>
	</shape>
	<shape type="rectangle">
		<transform name="toWorld">
			<rotate x="1" angle="-90"/>
			<rotate y="1" angle="20"/>
			<scale value="0.9"/>
			<translate y="1.1"/>
		</transform>
		<bsdf type="mask">
			<texture type="checkerboard" name="opacity">
				<rgb name="color0" value="1"/>
				<rgb name="color1" value="0"/>
				<float name="uscale" value="3"/>
				<float name="vscale" value="3"/>
			</texture>
			<bsdf type="twosided">
				<bsdf type="diffuse">
					<srgb name="reflectance" value="0.2, 0.6, 0.15"/>
				</bsdf>
			</bsdf>
		</bsdf>
	</shape>
	<shape type="rectangle">
		<transform name="toWorld">
			<scale x="0.6" y="0.5"/>
			<translate x="0.8" y="0.5" z="1.2"/>
		</transform>
		<bsdf type="mask">
			<spectrum name="opacity" value="0.4"/>
			<bsdf type="twosided">
				<bsdf type="diffuse">
					<rgb name="reflectance" value="0.8, 0.1, 0.1"/>
				</bsdf>
			</bsdf>
		</bsdf>
	</shape>
	<shape type="rectangle">
		<transform name="toWorld">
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
