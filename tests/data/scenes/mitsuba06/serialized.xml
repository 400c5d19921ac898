<scene version="0.6.0">
<!-- Two shapes from Mitsuba serialized files (versions 4 and 3, single and double
     precision); serialized-mitsuba06-4096spp.exr is Mitsuba 0.6.0 rendering this file at
     4096 spp (the sample count edited only). -->
	<integrator type="direct"/>
	<sensor type="perspective">
		<float name="fov" value="45"/>
		<transform name="toWorld"><lookAt origin="0.6, 0.8, 4" target="0.2, 0.2, 0" up="0, 1, 0"/></transform>
		<sampler type="independent"><integer name="sampleCount" value="64"/></sampler>
		<film type="hdrfilm"><integer name="width" value="64"/><integer name="height" value="48"/><rfilter type="box"/></film>
	</sensor>
	<shape type="serialized"><string name="filename" value="../../meshes/two_shapes_v4.serialized"/><integer name="shapeIndex" value="0"/>
		<bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.2, 0.2"/></bsdf></shape>
	<shape type="serialized"><string name="filename" value="../../meshes/two_shapes_v3.serialized"/><integer name="shapeIndex" value="1"/>
		<transform name="toWorld"><translate x="-0.3" y="-0.2" z="0.5"/></transform>
		<bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.8, 0.2"/></bsdf></shape>
	<emitter type="constant"><rgb name="radiance" value="1"/></emitter>
</scene>
