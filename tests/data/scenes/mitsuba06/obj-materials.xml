<?xml version="1.0" encoding="utf-8"?>
<!-- Mitsuba 0.6 reading an OBJ's .mtl materials (its default): diffuse Kd, a map_Kd label
     with a bump map, an illum-5 conductor and a map_d cut-out, in front of a grey wall, under a small sphere light (not a
     point light: Mitsuba's shadow rays do not pass a mask's holes, and BSDF sampling cannot
     reach a point light, so it would lose the light through them). -->
<scene version="0.6.0">
	<integrator type="path">
		<integer name="maxDepth" value="6"/>
	</integrator>
	<sensor type="perspective">
		<float name="fov" value="55"/>
		<transform name="toWorld">
			<lookAt origin="0, 0.8, 3" target="0, 0.5, 0" up="0, 1, 0"/>
		</transform>
		<sampler type="independent">
			<integer name="sampleCount" value="64"/>
		</sampler>
		<film type="hdrfilm">
			<integer name="width" value="96"/>
			<integer name="height" value="48"/>
			<rfilter type="box"/>
		</film>
	</sensor>
	<shape type="obj">
		<string name="filename" value="../../meshes/mtl/panels.obj"/>
	</shape>
	<shape type="rectangle">
		<transform name="toWorld">
			<scale x="3" y="2"/>
			<translate z="-0.5"/>
		</transform>
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.5"/>
		</bsdf>
	</shape>
	<shape type="sphere">
		<point name="center" x="0.5" y="1.5" z="2"/>
		<float name="radius" value="0.25"/>
		<emitter type="area">
			<spectrum name="radiance" value="30"/>
		</emitter>
	</shape>
	<emitter type="constant">
		<rgb name="radiance" value="0.2"/>
	</emitter>
</scene>
