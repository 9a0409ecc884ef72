// Work that may never return, given a wall-clock bound: the teardown of DDS
// entities. Fast DDS 2.9.1's event thread can deadlock with a thread that
// deletes a reader or a participant (eProsima/Fast-DDS#6502: the deleting
// thread waits in ResourceEvent::unregister_timer for the event thread, which
// waits for a mutex the deleting thread holds), and a process that waits for
// it never ends. docs/reliability.md says what each node does then.
#pragma once

#include <functional>

namespace continuum::node {

/// Runs `work` on a thread of its own and waits for it at most limit_s (wall
/// clock, s). True: it returned. False: it has not; its thread is left
/// running with what `work` holds, and the caller ends the process
/// (std::_Exit, once its output is written) rather than wait for it.
bool returns_within(std::function<void()> work, double limit_s);

}  // namespace continuum::node
