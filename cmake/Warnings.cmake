# One warning policy for every target of ours; errors only where CI asks for them.
# Missing-field-initializers is off: `VkFooInfo info{VK_STRUCTURE_TYPE_FOO}` is the Vulkan idiom.
# Restrict is off on GCC: GCC 12 reports false -Wrestrict on std::string concatenation at
# -O2/-O3 (GCC bug 105651), which would fail CI's -Werror on correct code.
function(speechface_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion -Wno-missing-field-initializers
    $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
    $<$<BOOL:${SPEECHFACE_WERROR}>:-Werror>)
endfunction()
