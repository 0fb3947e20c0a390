#include "mailbox.hpp"

#include <climits>
#include <thread>

#include "ho2/errors.hpp"

namespace ho2 {
namespace {

constexpr int kTag = 7;  // every ho2 message; kinds are in the frame (actor_messages.hpp)

void check(int code, const char* call) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  throw MessageError(std::string(call) + " failed: " + std::string(text, static_cast<std::size_t>(length)));
}

}  // namespace

MpiSession::MpiSession() {
  int provided = 0;
  check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided), "MPI_Init_thread");
  if (provided < MPI_THREAD_SERIALIZED) {
    MPI_Finalize();
    throw Unavailable("this MPI library does not support MPI_THREAD_SERIALIZED, which a distributed run needs");
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  char name[MPI_MAX_PROCESSOR_NAME];
  int length = 0;
  MPI_Get_processor_name(name, &length);
  host_.assign(name, static_cast<std::size_t>(length));
}

MpiSession::~MpiSession() { MPI_Finalize(); }

void MpiSession::broadcast(std::string& bytes) const {
  std::uint64_t size = bytes.size();
  check(MPI_Bcast(&size, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD), "MPI_Bcast");
  if (size > static_cast<std::uint64_t>(INT_MAX)) throw MessageError("startup message of " + std::to_string(size) + " bytes");
  bytes.resize(size);
  check(MPI_Bcast(bytes.data(), static_cast<int>(size), MPI_BYTE, 0, MPI_COMM_WORLD), "MPI_Bcast");
}

void Mailbox::send(int destination, std::string bytes) {
  if (bytes.size() > static_cast<std::size_t>(INT_MAX))
    throw MessageError("a message of " + std::to_string(bytes.size()) + " bytes is larger than MPI's 2 GiB count limit");
  Pending& p = pending_.emplace_back();
  p.bytes = std::move(bytes);
  check(MPI_Isend(p.bytes.data(), static_cast<int>(p.bytes.size()), MPI_BYTE, destination, kTag, MPI_COMM_WORLD,
                  &p.request),
        "MPI_Isend");
}

std::optional<Received> Mailbox::poll() {
  int flag = 0;
  MPI_Message message;
  MPI_Status status;
  check(MPI_Improbe(MPI_ANY_SOURCE, kTag, MPI_COMM_WORLD, &flag, &message, &status), "MPI_Improbe");
  if (!flag) return std::nullopt;
  int count = 0;
  check(MPI_Get_count(&status, MPI_BYTE, &count), "MPI_Get_count");
  Received r;
  r.source = status.MPI_SOURCE;
  r.bytes.resize(static_cast<std::size_t>(count));
  check(MPI_Mrecv(r.bytes.data(), count, MPI_BYTE, &message, MPI_STATUS_IGNORE), "MPI_Mrecv");
  return r;
}

bool Mailbox::progress() {
  for (auto it = pending_.begin(); it != pending_.end();) {
    int done = 0;
    check(MPI_Test(&it->request, &done, MPI_STATUS_IGNORE), "MPI_Test");
    it = done ? pending_.erase(it) : std::next(it);
  }
  return pending_.empty();
}

bool Mailbox::flush(std::chrono::steady_clock::time_point deadline) {
  while (!progress()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return true;
}

}  // namespace ho2
