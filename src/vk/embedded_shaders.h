// SPIR-V of every shader under shaders/, compiled at build time and linked in.
#pragma once
#include <cstdint>
#include <span>
#include <string_view>

namespace speechface::vk {
// `name` is the shader's file name, e.g. "scale_buffer.comp"; empty span when unknown.
std::span<const uint32_t> embedded_shader(std::string_view name);
}  // namespace speechface::vk
