// A compressed payload decoded once into a temporary stored file, so that every brick (of one
// process, or of many ranks) then reads only its own bytes with a seek per x-run, instead of
// decoding the stream from its start again for each brick (deflate cannot seek). It costs disk
// — the decoded payload's size — and is refused with a message when the directory lacks it.
// docs/LARGE.md, "Compressed input", has the figures against a seek index.
#pragma once

#include <cstdint>
#include <string>

namespace hso_tools {

// Where temporary copies go when no directory is given: $TMPDIR, else /tmp.
std::string default_temporary_directory();

// What a directory offers a copy: free bytes for an unprivileged writer, and whether it is held
// in memory (tmpfs / ramfs: a copy there takes RAM, not disk). Throws ToolError if `dir` is not
// a directory this process can use.
struct DirectoryRoom {
    uint64_t free_bytes = 0;
    bool in_memory = false;
};
DirectoryRoom directory_room(const std::string &dir);
// Throws ToolError unless `room` holds `bytes` plus a reserve of 1/64 of them (at least 64 MiB),
// so a copy never fills a disk to the last block; `what` names the data in the message.
void check_room(const std::string &dir, const DirectoryRoom &room, uint64_t bytes, const std::string &what);

// A temporary file of exactly `bytes`, written once in order and then read by path.
class PayloadCopy {
   public:
    // Creates it in `dir` under an unpredictable name (mkstemp, mode 0600) and reserves its
    // blocks (posix_fallocate), after check_room. shared = false: the name is removed at once
    // and the file read through this process's descriptor (/proc/self/fd/N), so it disappears
    // however the process ends; shared = true: the name stays until remove_name() (or the
    // destructor), for other processes to open (PayloadCopyReader).
    PayloadCopy(const std::string &dir, uint64_t bytes, const std::string &what, bool shared);
    ~PayloadCopy();
    PayloadCopy(const PayloadCopy &) = delete;
    PayloadCopy &operator=(const PayloadCopy &) = delete;

    void append(const unsigned char *data, uint64_t n);
    // After the last append: throws ToolError unless exactly `bytes` were written.
    void finish();
    const std::string &name() const { return name_; }  // "" once removed
    std::string read_path() const;                       // a path this process opens it by
    void remove_name();
    bool in_memory() const { return in_memory_; }

   private:
    int fd_ = -1;
    std::string name_, dir_;
    uint64_t bytes_ = 0, written_ = 0;
    bool in_memory_ = false;
};

// Another process's shared copy, held open by descriptor so that its name may go.
class PayloadCopyReader {
   public:
    explicit PayloadCopyReader(const std::string &name);
    ~PayloadCopyReader();
    PayloadCopyReader(const PayloadCopyReader &) = delete;
    PayloadCopyReader &operator=(const PayloadCopyReader &) = delete;
    std::string read_path() const;

   private:
    int fd_ = -1;
    std::string name_;
};

}  // namespace hso_tools
