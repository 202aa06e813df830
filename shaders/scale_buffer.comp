#version 450
// y[i] = a * x[i] + b * i + c: the smallest real compute pass, used by the GPU self-test
// (c is a specialization constant, 0 unless the pipeline sets it).
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Input { float x[]; };
layout(std430, binding = 1) writeonly buffer Output { float y[]; };
layout(push_constant) uniform Params { float a; float b; uint count; } params;
layout(constant_id = 0) const int kOffset = 0;

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= params.count) return;
  y[i] = params.a * x[i] + params.b * float(i) + float(kOffset);
}
