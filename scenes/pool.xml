<?xml version="1.0" encoding="utf-8"?>
<!-- A swimming pool under the sun: a 4 × 4 m basin 1.5 m deep, tiled (textures/pool-tiles*.png),
     filled to 0.1 m below the rim with water, one `waves` sheet (smooth dielectric, η = 1.33,
     normals up into the air). The sun throws its caustics through the water onto the floor
     and the walls. The sun is a sphere of 1° angular radius (-D sun=sphere, the default,
     which the path tracer reaches from under the water, as fireflies) or a directional
     emitter of the same irradiance (-D sun=directional: a delta light the path tracer cannot
     reach through the water, so only the sky lights what lies under it) or the sun of
     textures/sky.exr with its sky (-D sun=envmap: caustic NEE takes the sun's texels);
     pool/sun-*.xml. A weak constant sky. -D water_res=950 gives the 1.8M-triangle water. -->
<scene version="3.0.0">
    <default name="spp" value="16"/>
    <default name="res" value="320"/>
    <default name="height" value="240"/>
    <default name="water_res" value="246"/>
    <default name="sun" value="sphere"/>

    <integrator type="path">
        <integer name="max_depth" value="10"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="60"/>
        <transform name="to_world">
            <lookat origin="0, 2.7, 3.9" target="0, -1.3, -0.5" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$height"/>
        </film>
    </sensor>

    <bsdf type="diffuse" id="tiles">
        <texture type="bitmap" name="reflectance">
            <string name="filename" value="textures/pool-tiles.png"/>
        </texture>
    </bsdf>
    <bsdf type="diffuse" id="wall-tiles">
        <texture type="bitmap" name="reflectance">
            <string name="filename" value="textures/pool-tiles-wall.png"/>
        </texture>
    </bsdf>
    <bsdf type="diffuse" id="stone">
        <rgb name="reflectance" value="0.55, 0.5, 0.44"/>
    </bsdf>

    <!-- The water: [-2, 2]² at y = -0.1, a uniform scale (the slopes stay 0.1). -->
    <shape type="waves" id="water">
        <integer name="resolution" value="$water_res"/>
        <transform name="to_world">
            <scale value="2"/>
            <rotate x="1" angle="-90"/>
            <translate y="-0.1"/>
        </transform>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.33"/>
            <string name="ext_ior" value="air"/>
        </bsdf>
    </shape>

    <!-- The basin, every face towards the water. -->
    <shape type="rectangle" id="floor">
        <transform name="to_world"> <scale value="2"/> <rotate x="1" angle="-90"/> <translate y="-1.5"/> </transform>
        <ref id="tiles"/>
    </shape>
    <shape type="rectangle" id="wall-back">
        <transform name="to_world"> <scale x="2" y="0.75"/> <translate y="-0.75" z="-2"/> </transform>
        <ref id="wall-tiles"/>
    </shape>
    <shape type="rectangle" id="wall-front">
        <transform name="to_world"> <scale x="2" y="0.75"/> <rotate y="1" angle="180"/> <translate y="-0.75" z="2"/> </transform>
        <ref id="wall-tiles"/>
    </shape>
    <shape type="rectangle" id="wall-left">
        <transform name="to_world"> <scale x="2" y="0.75"/> <rotate y="1" angle="90"/> <translate x="-2" y="-0.75"/> </transform>
        <ref id="wall-tiles"/>
    </shape>
    <shape type="rectangle" id="wall-right">
        <transform name="to_world"> <scale x="2" y="0.75"/> <rotate y="1" angle="-90"/> <translate x="2" y="-0.75"/> </transform>
        <ref id="wall-tiles"/>
    </shape>

    <!-- The deck around it at y = 0: four strips out to ±8 m. -->
    <shape type="rectangle" id="deck-back">
        <transform name="to_world"> <scale x="8" y="3"/> <rotate x="1" angle="-90"/> <translate z="-5"/> </transform>
        <ref id="stone"/>
    </shape>
    <shape type="rectangle" id="deck-front">
        <transform name="to_world"> <scale x="8" y="3"/> <rotate x="1" angle="-90"/> <translate z="5"/> </transform>
        <ref id="stone"/>
    </shape>
    <shape type="rectangle" id="deck-left">
        <transform name="to_world"> <scale x="3" y="2"/> <rotate x="1" angle="-90"/> <translate x="-5"/> </transform>
        <ref id="stone"/>
    </shape>
    <shape type="rectangle" id="deck-right">
        <transform name="to_world"> <scale x="3" y="2"/> <rotate x="1" angle="-90"/> <translate x="5"/> </transform>
        <ref id="stone"/>
    </shape>

    <!-- The sun travels along (0.35, -1, -0.45): 60° high, behind the camera. -->
    <include filename="pool/sun-$sun.xml"/>
    <emitter type="constant">
        <rgb name="radiance" value="0.2, 0.25, 0.32"/>
    </emitter>
</scene>
