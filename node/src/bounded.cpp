#include "continuum/node/bounded.hpp"

#include <chrono>
#include <future>
#include <memory>
#include <thread>

namespace continuum::node {

bool returns_within(std::function<void()> work, double limit_s) {
  auto done = std::make_shared<std::promise<void>>();
  std::future<void> returned = done->get_future();
  std::thread t([work = std::move(work), done] {
    work();
    done->set_value();
  });
  if (returned.wait_for(std::chrono::duration<double>(limit_s)) == std::future_status::ready) {
    t.join();
    return true;
  }
  t.detach();  // it owns what it tears down; the process ends without it
  return false;
}

}  // namespace continuum::node
