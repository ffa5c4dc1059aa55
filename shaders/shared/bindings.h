// Descriptor bindings and specialization-constant ids, defined once for GLSL and C++.
#ifndef BOXCAST_BINDINGS_H
#define BOXCAST_BINDINGS_H

// The compute passes' shared sizes (runtime/tiled_instances.h, runtime/small_instances.h).
#define BC_TILE_PIXELS 8                  // a tile of the tiled pass is this many pixels square
#define BC_COMPUTE_GROUPS_PER_ROW 32768u  // dispatches are 2D: group (x, y) is slot y * this + x

// Set 0: per frame.
#define BC_BINDING_FRAME 0      // uniform FrameUniforms
#define BC_BINDING_INSTANCES 1  // readonly buffer InstanceData[]
#define BC_BINDING_OCCLUDER_DEPTH 2  // sampler2D: the depth buffer as it was before this batch
#define BC_BINDING_COUNTERS 3        // buffer: debug counters (shaded fragments)
#define BC_BINDING_NEAREST_HIT 4     // buffer uint64[w*h]: nearest hit per pixel (nearest_hit.h)
#define BC_BINDING_DRAW_ORDER 5      // readonly buffer uint[]: per drawn box, its index in InstanceData[]
// The `shadows` effect's map (shaders/shadow_map.glsl); 1-texel stand-ins without it.
#define BC_BINDING_SHADOW_DEPTH 6    // sampler2D: depth from the light, 1 nearest it (0 = nothing)
#define BC_BINDING_SHADOW_OBJECTS 7  // usampler2D: the object nearest the light per texel (0 = none)
#define BC_BINDING_ENVIRONMENT 8     // samplerCube: the scene's environment image (a 1-texel stand-in without one)
// Set 1: per pack. Each pack binds all ten; the representation it is not drawn with, layers 4..7
// of a 4-layer pack, and the cap flags of a pack without caps get a 1-texel stand-in.
#define BC_BINDING_DEPTH_LAYERS 0  // sampler2D, RGBA = planar layers 0..3 (an atlas if animated)
#define BC_BINDING_NORMALS 1       // sampler2DArray: planar layer l at l; cube face f layer l at f*L+l
#define BC_BINDING_CUBE_LAYERS 2   // sampler2DArray, 6 layers = cube faces +X -X +Y -Y +Z -Z
#define BC_BINDING_ALBEDO 3        // sampler2DArray, indexed like the normals
#define BC_BINDING_DEPTH_LAYERS_HIGH 4  // sampler2D, RGBA = planar layers 4..7 of an 8-layer pack
#define BC_BINDING_CUBE_LAYERS_HIGH 5   // sampler2DArray, 6 layers: cube layers 4..7 of an 8-layer cube map
// Cap flags (raycast.h, "Caps"), laid out like the depth layers above: channel c = layer c, 1 a cap.
#define BC_BINDING_CAP_LAYERS 6         // sampler2D: planar layers 0..3
#define BC_BINDING_CAP_LAYERS_HIGH 7    // sampler2D: planar layers 4..7
#define BC_BINDING_CUBE_CAPS 8          // sampler2DArray, 6 faces: cube layers 0..3
#define BC_BINDING_CUBE_CAPS_HIGH 9     // sampler2DArray, 6 faces: cube layers 4..7
#define BC_PACK_BINDINGS 10             // bindings in set 1

// Set 2: per part of a polygon mesh (runtime/gpu_mesh.h), read by the mesh pass alone.
#define BC_SET_MESH_MATERIAL 2
#define BC_BINDING_MESH_ALBEDO 0  // sampler2D, sRGB: the part's albedo texture (a white texel without one)

// The nearest-hit seed and resolve compute passes (runtime/nearest_hit.h), their own set 0.
#define BC_NEAREST_BUFFER 0       // buffer uint64[w*h]
#define BC_NEAREST_SCENE_DEPTH 1  // sampler2D: the meshes' depth (seed)
#define BC_NEAREST_COLOR 2        // image2D rgba8: the colour target (resolve)
#define BC_NEAREST_DEPTH_OUT 3    // buffer float[w*h]: resolved depth, copied into the depth target

// Specialization constants of the impostor fragment shader.
#define BC_SPEC_LINEAR_STEPS 0  // linear search steps across the box (Risser: 10)
#define BC_SPEC_REFINE_STEPS 1  // binary refinement steps after the first inside sample (8)
#define BC_SPEC_OCCLUSION_TEST 2  // bool: skip fragments whose box entry is behind earlier batches
#define BC_SPEC_COUNT_FRAGMENTS 3  // bool: count fragments that march (debug)
#define BC_SPEC_CUBE 4             // bool: cube-map representation (else planar)
#define BC_SPEC_ANIMATED 5         // bool: pick the frame's tile of an animation atlas
#define BC_SPEC_SEARCH 6           // int: search method, SearchMethod (kSearch* in raycast.h)
#define BC_SPEC_EIGHT_LAYERS 7     // bool: layers 4..7 too (BC_BINDING_DEPTH_LAYERS_HIGH or _CUBE_LAYERS_HIGH)
#define BC_SPEC_CAPS 8             // bool: the pack flags caps (BC_BINDING_CAP_LAYERS..), searched through
#define BC_SPEC_FRONT_FACES 16      // bool: drawn with front faces (nearest-hit pass)
// Effects (impostor_effects.glsl), each off unless the scene asks for it.
#define BC_SPEC_SELF_SHADOWING 9    // bool: a search toward the light from the hit (ambient only if it meets the volume)
#define BC_SPEC_SHADOW_OFFSET 10    // float: where that search starts off the hit, in depth cells
#define BC_SPEC_SHADOW_SAMPLES 30   // int: directions over the light's disc it searches (1: hard)
#define BC_SPEC_LIGHT_RADIUS 31     // float: the light's angular radius (radians) they spread over
#define BC_SPEC_ABSORPTION 11       // bool: the volume is transparent and absorbs (Beer-Lambert) what lies behind
#define BC_SPEC_ABSORPTION_R 12     // float: the pack's absorption coefficient per world unit, red
#define BC_SPEC_ABSORPTION_G 13     // float: likewise green
#define BC_SPEC_ABSORPTION_B 14     // float: likewise blue
#define BC_SPEC_REFLECTION 17       // bool: the environment mirrored by Schlick's Fresnel (impostor_optics.glsl)
#define BC_SPEC_NORMAL_REFLECTANCE 18  // float: the pack's reflectance at normal incidence (Schlick's F0)
#define BC_SPEC_REFRACTION 19       // bool: the view ray bends into the volume and out (Snell, total internal reflection)
#define BC_SPEC_IOR 20              // float: the pack's index of refraction
#define BC_SPEC_ENVIRONMENT_MAP 33  // bool: what rays leaving the scene see is BC_BINDING_ENVIRONMENT (else the procedural sky)
#define BC_SPEC_SHADOWS 32          // bool: other objects' shadows, looked up in the shadow map (meshes: mesh_shadowed_frag)

#endif
