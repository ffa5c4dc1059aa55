// Descriptor bindings and specialization-constant ids, defined once for GLSL and C++.
#ifndef BOXCAST_BINDINGS_H
#define BOXCAST_BINDINGS_H

// Set 0: per frame.
#define BC_BINDING_FRAME 0      // uniform FrameUniforms
#define BC_BINDING_INSTANCES 1  // readonly buffer InstanceData[]
// Set 1: per pack.
#define BC_BINDING_DEPTH_LAYERS 0  // sampler2D, RGBA = planar layers 0..3
#define BC_BINDING_NORMALS 1       // sampler2DArray, one RGB layer per depth layer

// Specialization constants of the impostor fragment shader.
#define BC_SPEC_LINEAR_STEPS 0  // linear search steps across the box (Risser: 10)
#define BC_SPEC_REFINE_STEPS 1  // binary refinement steps after the first inside sample (8)

#endif
