<?xml version="1.0" encoding="utf-8"?>
<!-- A Mitsuba 0.6 scene as Mitsuba 0.6 writes them: camelCase names, <lookAt>, <srgb>,
     ldrfilm, ldsampler, the direct integrator, Beckmann by default, uoffset on a texture. -->
<scene version="0.6.0">
	<integrator type="direct">
		<integer name="emitterSamples" value="1"/>
		<integer name="bsdfSamples" value="1"/>
		<boolean name="strictNormals" value="true"/>
	</integrator>

	<sensor type="perspective">
		<float name="fov" value="40"/>
		<string name="fovAxis" value="x"/>
		<float name="nearClip" value="0.01"/>
		<float name="focusDistance" value="5"/>
		<transform name="toWorld">
			<lookAt origin="0, 1.5, 5" target="0, 0.3, 0" up="0, 1, 0"/>
		</transform>
		<sampler type="ldsampler">
			<integer name="sampleCount" value="16"/>
			<integer name="dimension" value="4"/>
		</sampler>
		<film type="ldrfilm">
			<integer name="width" value="48"/>
			<integer name="height" value="32"/>
			<float name="gamma" value="2.2"/>
			<boolean name="banner" value="false"/>
			<rfilter type="gaussian"/>
		</film>
	</sensor>

	<bsdf type="diffuse" id="floor">
		<srgb name="diffuseReflectance" value="#b0b0a0"/>
	</bsdf>
	<bsdf type="roughconductor" id="rough">
		<string name="material" value="Cu"/>
		<float name="alpha" value="0.2"/>
	</bsdf>
	<bsdf type="dielectric" id="glass">
		<string name="intIOR" value="bk7"/>
		<float name="extIOR" value="1.0"/>
	</bsdf>
	<bsdf type="conductor" id="mirror">
		<string name="material" value="Ag"/>
	</bsdf>

	<shape type="rectangle">
		<transform name="toWorld">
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
			<spectrum name="radiance" value="20"/>
			<float name="samplingWeight" value="1"/>
		</emitter>
	</shape>
	<emitter type="constant">
		<srgb name="radiance" value="0.2"/>
	</emitter>
</scene>
