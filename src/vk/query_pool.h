// GPU timestamps with names: one VkQueryPool owned by one object, its slots addressed by
// the name of the instant they mark ("morph", "raster", ...) instead of by hand-counted
// indices, and the elapsed time between two of them in milliseconds.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <vulkan/vulkan.h>

#include "vk/context.h"

namespace speechface::vk {

class TimestampQueries {
 public:
  TimestampQueries(const Context& ctx, std::vector<std::string> names);
  ~TimestampQueries();
  TimestampQueries(const TimestampQueries&) = delete;
  TimestampQueries& operator=(const TimestampQueries&) = delete;

  void reset(VkCommandBuffer cmd) const;  // record before the first write of a submission
  void write(VkCommandBuffer cmd, std::string_view name,
             VkPipelineStageFlagBits stage = VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT) const;
  // After the commands have completed: fetches every slot (waits for the results).
  void read();
  double elapsed_ms(std::string_view from, std::string_view to) const;  // from the last read()

 private:
  uint32_t slot(std::string_view name) const;  // throws Error for an unknown name
  const Context& ctx_;
  std::vector<std::string> names_;
  VkQueryPool pool_ = VK_NULL_HANDLE;
  std::vector<uint64_t> values_;
};

}  // namespace speechface::vk
