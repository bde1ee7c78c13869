// Support shared by the fuzz targets that hand the engine SQLite files or SQL text (results_db,
// query_guard; README.md here): a scratch folder of the process's own for the DB files, reading
// and writing whole files, and a bound on the work SQLite may do for one input.
#ifndef LADDER_TESTS_FUZZ_DB_SUPPORT_H_
#define LADDER_TESTS_FUZZ_DB_SUPPORT_H_

#include <sqlite3.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "fuzz_support.h"

// The C library's allocator itself, beneath AddressSanitizer's interceptors: glibc exports it
// under these reserved names, which is why they are reserved.
extern "C" {
void* __libc_malloc(size_t size);            // NOLINT(bugprone-reserved-identifier)
void* __libc_realloc(void* p, size_t size);  // NOLINT(bugprone-reserved-identifier)
void __libc_free(void* p);                   // NOLINT(bugprone-reserved-identifier)
}

namespace ladder::fuzz {

/// A folder made for this process on first use and removed when it exits normally: in /dev/shm
/// where there is one (memory-backed, so that SQLite's syncs cost nothing), else in the temp
/// folder (TMPDIR). A crashed run leaves it behind, with the DB that crashed it.
inline const std::filesystem::path& ScratchFolder() {
  static const std::filesystem::path* const folder = [] {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::path base = "/dev/shm";
    if (!fs::is_directory(base, ec) || access(base.c_str(), W_OK) != 0) {
      base = fs::temp_directory_path(ec);
    }
    std::string pattern = (base / "ladder-fuzz-XXXXXX").string();
    FUZZ_CHECK_MSG(mkdtemp(pattern.data()) != nullptr, "cannot make a folder in " + base.string());
    auto* made = new fs::path(pattern);  // never freed: used until the process exits
    std::atexit([] {
      std::error_code ignored;
      fs::remove_all(*folder, ignored);
    });
    return made;
  }();
  return *folder;
}

/// The file's bytes ("" if it cannot be read), in one read: the targets read their DB files
/// after every input, and a read character by character (istreambuf_iterator) took most of the
/// time of query_guard.
inline std::string ReadBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return {};
  std::string bytes(static_cast<size_t>(in.tellg()), '\0');
  in.seekg(0);
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  bytes.resize(static_cast<size_t>(in.gcount()));
  return bytes;
}

/// Whether the file holds exactly `bytes`. Reads into a buffer kept between calls, so that a check
/// after every input allocates nothing (query_guard's DB is some 200 KiB).
inline bool FileHolds(const std::filesystem::path& path, const std::string& bytes) {
  static std::string buffer;
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in || static_cast<size_t>(in.tellg()) != bytes.size()) return false;
  buffer.resize(bytes.size());
  in.seekg(0);
  in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
  return static_cast<size_t>(in.gcount()) == bytes.size() && buffer == bytes;
}

inline void WriteBytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  FUZZ_CHECK_MSG(out.good(), "cannot write " + path.string());
}

/// Removes `db` and the journal files SQLite keeps beside it.
inline void RemoveDb(const std::filesystem::path& db) {
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
    std::filesystem::remove(db.string() + suffix, ec);
  }
}

namespace internal {

struct SqliteBudget {
  int64_t left = 0;
  int64_t per_input = 0;
};

inline SqliteBudget& Budget() {
  static SqliteBudget budget;
  return budget;
}

// Called every kSqliteProgressStride virtual-machine instructions of any statement; a non-zero
// answer interrupts it (SQLITE_INTERRUPT, which the engine reports as its own error).
inline int OnSqliteProgress(void* /*unused*/) {
  return --Budget().left < 0 ? 1 : 0;
}

inline constexpr int kSqliteProgressStride = 100;
// Longest string or blob a statement may make: a query such as zeroblob(1e9) or a join of
// printf('%.*c', 1e6, 'x') would otherwise take gigabytes, which the fuzzer reports as running
// out of memory although the engine does what it is asked.
inline constexpr int kSqliteMaxLength = 1 << 16;

// Run by SQLite for every connection opened in this process (sqlite3_auto_extension), the
// engine's included.
inline int BoundConnection(sqlite3* db, const char** /*error*/,
                           const sqlite3_api_routines* /*api*/) {
  sqlite3_progress_handler(db, kSqliteProgressStride, OnSqliteProgress, nullptr);
  sqlite3_limit(db, SQLITE_LIMIT_LENGTH, kSqliteMaxLength);
  return SQLITE_OK;
}

}  // namespace internal

/// Bounds what SQLite does for one input, whatever the input: every statement of every
/// connection the process opens is interrupted once the input's statements have run
/// `instructions` virtual-machine instructions in all (an infinite recursive query, a join of
/// many tables), and no string or blob may exceed 64 KiB. Call at the start of every input; the
/// first call installs the bound.
inline void BoundSqliteWork(int64_t instructions) {
  static const bool installed = [] {
    // sqlite3_auto_extension takes the entry point as a plain void(*)(void), as it is declared.
    using Entry = void (*)();
    FUZZ_CHECK(sqlite3_auto_extension(reinterpret_cast<Entry>(&internal::BoundConnection)) ==
               SQLITE_OK);
    return true;
  }();
  (void)installed;
  internal::Budget().per_input = instructions / internal::kSqliteProgressStride;
  internal::Budget().left = internal::Budget().per_input;
}

namespace internal {

// SQLite's allocations straight from the C library, each with its size in a header. SQLite is
// not instrumented, and the Debian build has no lookaside: it makes thousands of small
// allocations per DB opened, and AddressSanitizer's bookkeeping of each (a stack trace, the
// quarantine) took more than half the time of results_db. What is lost, the leak check of
// SQLite's memory, SqliteMemoryBalanced checks exactly, after every input.
constexpr size_t kSqliteHeader = 16;
inline void* SqliteMalloc(int n) {
  auto* p = static_cast<char*>(__libc_malloc(static_cast<size_t>(n) + kSqliteHeader));
  if (p == nullptr) return nullptr;
  std::memcpy(p, &n, sizeof n);
  return p + kSqliteHeader;
}
inline void SqliteFree(void* p) {
  if (p != nullptr) __libc_free(static_cast<char*>(p) - kSqliteHeader);
}
inline void* SqliteRealloc(void* p, int n) {
  if (p == nullptr) return SqliteMalloc(n);
  auto* q = static_cast<char*>(__libc_realloc(static_cast<char*>(p) - kSqliteHeader,
                                              static_cast<size_t>(n) + kSqliteHeader));
  if (q == nullptr) return nullptr;
  std::memcpy(q, &n, sizeof n);
  return q + kSqliteHeader;
}
inline int SqliteSize(void* p) {
  int n = 0;
  if (p != nullptr) std::memcpy(&n, static_cast<char*>(p) - kSqliteHeader, sizeof n);
  return n;
}
inline int SqliteRoundup(int n) {
  return (n + 7) & ~7;
}
inline int SqliteInit(void*) {
  return SQLITE_OK;
}
inline void SqliteShutdown(void*) {}

}  // namespace internal

/// Gives SQLite the C library's allocator (above). Call before anything else of SQLite runs.
inline void UseFastSqliteMemory() {
  static const bool installed = [] {
    static const sqlite3_mem_methods methods = {&internal::SqliteMalloc,   &internal::SqliteFree,
                                                &internal::SqliteRealloc,  &internal::SqliteSize,
                                                &internal::SqliteRoundup,  &internal::SqliteInit,
                                                &internal::SqliteShutdown, nullptr};
    FUZZ_CHECK_MSG(sqlite3_config(SQLITE_CONFIG_MALLOC, &methods) == SQLITE_OK,
                   "SQLite was used before UseFastSqliteMemory");
    return true;
  }();
  (void)installed;
}

/// Property: when an input is done, SQLite holds exactly the memory it held when the first
/// input was done (what it keeps for good, such as the auto extension), so every connection and
/// statement an opener made on the way, its error paths included, was closed.
inline void SqliteMemoryBalanced() {
  static const sqlite3_int64 baseline = sqlite3_memory_used();
  const sqlite3_int64 now = sqlite3_memory_used();
  FUZZ_CHECK_MSG(now == baseline, "SQLite holds " + std::to_string(now - baseline) +
                                      " bytes more than after the first input: a connection or a "
                                      "statement was left open");
}

/// Whether the bound of BoundSqliteWork was reached since the input began.
inline bool SqliteBudgetSpent() {
  return internal::Budget().left < 0;
}

}  // namespace ladder::fuzz

#endif  // LADDER_TESTS_FUZZ_DB_SUPPORT_H_
