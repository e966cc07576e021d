// SIGINT and SIGTERM ask a service to stop: its loop sees stop_requested() and ends cleanly
// (status published, participant deleted, shared-memory segments released).
#pragma once

namespace armloop {

void install_stop_handlers();
bool stop_requested();

}  // namespace armloop
