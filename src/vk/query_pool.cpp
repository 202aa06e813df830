#include "vk/query_pool.h"

#include <algorithm>

#include "core/error.h"

namespace speechface::vk {

TimestampQueries::TimestampQueries(const Context& ctx, std::vector<std::string> names)
    : ctx_(ctx), names_(std::move(names)), values_(names_.size(), 0) {
  VkQueryPoolCreateInfo q{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
  q.queryType = VK_QUERY_TYPE_TIMESTAMP;
  q.queryCount = static_cast<uint32_t>(names_.size());
  check(vkCreateQueryPool(ctx_.device(), &q, nullptr, &pool_), "vkCreateQueryPool");
}

TimestampQueries::~TimestampQueries() {
  if (pool_) vkDestroyQueryPool(ctx_.device(), pool_, nullptr);
}

uint32_t TimestampQueries::slot(std::string_view name) const {
  const auto it = std::find(names_.begin(), names_.end(), name);
  if (it == names_.end()) throw Error("timestamp queries: no instant named '" + std::string(name) + "'");
  return static_cast<uint32_t>(it - names_.begin());
}

void TimestampQueries::reset(VkCommandBuffer cmd) const {
  vkCmdResetQueryPool(cmd, pool_, 0, static_cast<uint32_t>(names_.size()));
}

void TimestampQueries::write(VkCommandBuffer cmd, std::string_view name, VkPipelineStageFlagBits stage) const {
  vkCmdWriteTimestamp(cmd, stage, pool_, slot(name));
}

void TimestampQueries::read() {
  check(vkGetQueryPoolResults(ctx_.device(), pool_, 0, static_cast<uint32_t>(values_.size()),
                              values_.size() * sizeof(uint64_t), values_.data(), sizeof(uint64_t),
                              VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
        "vkGetQueryPoolResults");
}

double TimestampQueries::elapsed_ms(std::string_view from, std::string_view to) const {
  return static_cast<double>(values_[slot(to)] - values_[slot(from)]) *
         static_cast<double>(ctx_.limits().timestampPeriod) * 1e-6;
}

}  // namespace speechface::vk
