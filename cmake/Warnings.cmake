# One warning policy for every target of ours; errors only where CI asks for them.
# Missing-field-initializers is off: `VkFooInfo info{VK_STRUCTURE_TYPE_FOO}` is the Vulkan idiom.
function(speechface_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion -Wno-missing-field-initializers $<$<BOOL:${SPEECHFACE_WERROR}>:-Werror>)
endfunction()
