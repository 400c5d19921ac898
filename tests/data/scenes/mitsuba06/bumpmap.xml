<?xml version="1.0" encoding="utf-8"?>
<!-- Mitsuba 0.6 bump maps: a diffuse floor and a rough gold plate bumped by a grey height
     map (gamma 1) through scale textures, under a point light and a dim environment. -->
<scene version="0.6.0">
	<integrator type="path">
		<integer name="maxDepth" value="4"/>
	</integrator>
	<sensor type="perspective">
		<float name="fov" value="45"/>
		<transform name="toWorld">
			<lookAt origin="0, 3, 3.5" target="0, 0, 0" up="0, 1, 0"/>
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
	<texture type="bitmap" id="bumps">
		<string name="filename" value="bumps.png"/>
		<float name="gamma" value="1"/>
		<float name="uscale" value="2"/>
		<float name="vscale" value="2"/>
	</texture>
	<shape type="rectangle">
		<transform name="toWorld">
			<rotate x="1" angle="-90"/>
			<scale value="3"/>
		</transform>
		<bsdf type="bumpmap">
			<texture type="scale">
				<float name="scale" value="0.1"/>
				<ref id="bumps"/>
			</texture>
			<bsdf type="diffuse">
				<rgb name="reflectance" value="0.6, 0.6, 0.55"/>
			</bsdf>
		</bsdf>
	</shape>
	<shape type="rectangle">
		<transform name="toWorld">
			<rotate x="1" angle="-60"/>
			<scale value="0.8"/>
			<translate x="0.3" y="0.6" z="-0.3"/>
		</transform>
		<bsdf type="bumpmap">
			<texture type="scale">
				<float name="scale" value="0.01"/>
				<ref id="bumps"/>
			</texture>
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
