<?xml version="1.0" encoding="utf-8"?>
<!-- A Mitsuba 0.6 scene of the common BSDFs: plastic, rough plastic, a mirror, glass, a thin
     dielectric pane, on a floor and a back wall from a serialized mesh, under an area light
     and a constant environment. -->
<scene version="0.6.0">
	<integrator type="path">
		<integer name="maxDepth" value="8"/>
	</integrator>
	<sensor type="perspective">
		<float name="fov" value="38"/>
		<transform name="toWorld">
			<lookAt origin="0, 1.4, 6" target="0, 0.45, 0" up="0, 1, 0"/>
		</transform>
		<sampler type="independent">
			<integer name="sampleCount" value="64"/>
		</sampler>
		<film type="hdrfilm">
			<integer name="width" value="96"/>
			<integer name="height" value="64"/>
			<rfilter type="box"/>
		</film>
	</sensor>

	<bsdf type="plastic" id="red-plastic">
		<srgb name="diffuseReflectance" value="#c03020"/>
		<float name="intIOR" value="1.49"/>
	</bsdf>
	<bsdf type="roughplastic" id="blue-roughplastic">
		<string name="distribution" value="ggx"/>
		<float name="alpha" value="0.2"/>
		<rgb name="diffuseReflectance" value="0.1, 0.2, 0.6"/>
	</bsdf>
	<bsdf type="conductor" id="mirror">
		<string name="material" value="none"/>
	</bsdf>
	<bsdf type="dielectric" id="glass">
		<string name="intIOR" value="bk7"/>
	</bsdf>
	<bsdf type="thindielectric" id="pane">
		<float name="intIOR" value="1.5"/>
	</bsdf>
	<bsdf type="diffuse" id="grey">
		<rgb name="reflectance" value="0.5"/>
	</bsdf>

	<shape type="serialized">
		<string name="filename" value="../../meshes/two_shapes_v4.serialized"/>
		<transform name="toWorld">
			<rotate x="1" angle="-90"/>
			<scale value="4"/>
		</transform>
		<ref id="grey"/>
	</shape>
	<shape type="serialized">
		<string name="filename" value="../../meshes/two_shapes_v4.serialized"/>
		<transform name="toWorld">
			<scale x="4" y="2" z="1"/>
			<translate y="2" z="-2"/>
		</transform>
		<ref id="grey"/>
	</shape>
	<shape type="sphere">
		<point name="center" x="-1.65" y="0.5" z="0"/>
		<float name="radius" value="0.5"/>
		<ref id="red-plastic"/>
	</shape>
	<shape type="sphere">
		<point name="center" x="-0.55" y="0.5" z="0"/>
		<float name="radius" value="0.5"/>
		<ref id="blue-roughplastic"/>
	</shape>
	<shape type="sphere">
		<point name="center" x="0.55" y="0.5" z="0"/>
		<float name="radius" value="0.5"/>
		<ref id="mirror"/>
	</shape>
	<shape type="sphere">
		<point name="center" x="1.65" y="0.5" z="0"/>
		<float name="radius" value="0.5"/>
		<ref id="glass"/>
	</shape>
	<shape type="rectangle">
		<transform name="toWorld">
			<scale x="0.6" y="0.45"/>
			<translate x="0" y="0.45" z="1.3"/>
		</transform>
		<ref id="pane"/>
	</shape>
	<shape type="sphere">
		<point name="center" x="1" y="3.5" z="2.5"/>
		<float name="radius" value="0.4"/>
		<emitter type="area">
			<rgb name="radiance" value="12"/>
		</emitter>
	</shape>
	<emitter type="constant">
		<rgb name="radiance" value="0.3"/>
	</emitter>
</scene>
