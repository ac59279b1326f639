#include "io/console/server_core.hpp"

#include <spdlog/spdlog.h>

#include <vector>

#include "io/console/session.hpp"

namespace rac::console {

void ServerCore::log(std::string_view line) const {
  if (config.log) {
    config.log(line);
  } else {
    spdlog::info("{}", line);
  }
}

void ServerCore::add(const std::shared_ptr<Session>& session) {
  sessions.emplace(session->id(), session);
  client_count.store(sessions.size(), std::memory_order_relaxed);
}

void ServerCore::remove(ClientId id) {
  // Erase after the map update so the session's destructor (possibly run here) sees a
  // consistent core.
  std::shared_ptr<Session> keep;
  if (auto it = sessions.find(id); it != sessions.end()) {
    keep = std::move(it->second);
    sessions.erase(it);
  }
  client_count.store(sessions.size(), std::memory_order_relaxed);
}

void ServerCore::close_all() {
  std::vector<std::shared_ptr<Session>> all;
  for (const auto& [id, session] : sessions) all.push_back(session);
  for (const auto& session : all) session->close("closed by server shutdown");
}

std::size_t ServerCore::count(bool remote, Admission admission) const {
  std::size_t n = 0;
  for (const auto& [id, session] : sessions) n += session->counts_as(remote, admission) ? 1 : 0;
  return n;
}

bool ServerCore::make_emergency_room() {
  const std::size_t taken =
      count(false, Admission::kEmergency) + count(true, Admission::kEmergency);
  if (taken < config.max_emergency) return true;
  for (const auto& [id, session] : sessions) {  // id order: the oldest first
    if (session->is_silent_emergency()) {
      const auto victim = session;  // refuse() may erase it from `sessions`
      victim->refuse("closed to make room on the reserved path (it sent nothing)");
      return true;
    }
  }
  return false;
}

void ServerCore::broadcast(const std::string& topic, const std::string& line) {
  // Copy first: delivering may disconnect a client, which edits `sessions`.
  std::vector<std::shared_ptr<Session>> targets;
  for (const auto& [id, session] : sessions) {
    if (session->wants(topic)) targets.push_back(session);
  }
  for (const auto& session : targets) session->deliver(line);
}

}  // namespace rac::console
