#pragma once
/// @file checked_output.hpp
/// Output files whose every write is checked: a run's outputs never hold half a row or claim a write that failed.
///
/// - `row_file`: a text file written in whole rows. Rows are formatted into a buffer and written with
///   POSIX write(); a failed or short write (disk full, `ulimit -f`, I/O error) truncates the file back to
///   its last complete row and throws `output_error` naming the file and the system's error. It counts the
///   bytes written and their CRC-32 (zlib), which a checkpoint records (checkpoint.hpp).
/// - `write_file_atomically`: the whole content into `<path>.tmp`, then rename() over `<path>`, so a reader
///   sees either the old file or the new one, never half of it (run.json).
///
///     aancf_program::row_file history("out/history.csv");
///     history.text("t,x\n");
///     history.row(0.0, 1.5);          // "0,1.5\n", numbers with 12 significant digits
///     history.cells(0.1); for (double v : r) history.cells(v); history.end_row();   // a row in parts
///     history.flush();                // throws output_error("writing out/history.csv failed: File too large")
///     aancf_program::write_file_atomically("out/run.json", report.dump(2) + "\n");
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

namespace aancf_program {

/// A write that failed: the message names the file and the system's error. Programs exit with status 1.
class output_error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// "<what> <path> failed: <strerror(error)>"
inline output_error output_failure(const std::string& what, const std::filesystem::path& path, int error) {
    return output_error(what + " " + path.string() + " failed: " + std::strerror(error));
}

/// A text file written in whole rows (see the file comment). Not copyable; closing is explicit (close()
/// throws on failure); the destructor only tries to flush and never throws.
class row_file {
public:
    /// Bytes buffered before a write() is issued.
    static constexpr std::size_t buffer_limit = 1 << 16;

    row_file() = default;
    explicit row_file(std::filesystem::path path) : path_(std::move(path)) {
        fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
        if (fd_ < 0) throw output_failure("opening", path_, errno);
        pending_ << std::setprecision(12);
    }
    row_file(const row_file&) = delete;
    row_file& operator=(const row_file&) = delete;
    row_file(row_file&& other) noexcept { *this = std::move(other); }
    row_file& operator=(row_file&& other) noexcept {
        if (this != &other) {
            discard();
            path_ = std::move(other.path_);
            fd_ = std::exchange(other.fd_, -1);
            committed_ = other.committed_;
            crc_ = other.crc_;
            row_started_ = other.row_started_;
            pending_ = std::move(other.pending_);
        }
        return *this;
    }
    ~row_file() {
        try {
            if (fd_ >= 0) flush();
        } catch (...) {}
        discard();
    }

    const std::filesystem::path& path() const { return path_; }
    bool is_open() const { return fd_ >= 0; }
    /// Bytes of the file written in full (after the last flush) and their CRC-32 (zlib's crc32).
    std::uint64_t bytes_written() const { return static_cast<std::uint64_t>(committed_); }
    std::uint32_t crc() const { return crc_; }

    /// Appends whole lines of text (must end with '\n', e.g. a header).
    void text(const std::string& lines) {
        pending_ << lines;
        flush_if_full();
    }

    /// Appends one row: the values separated by commas, then '\n'.
    template <class First, class... Rest>
    void row(const First& first, const Rest&... rest) {
        pending_ << first;
        ((pending_ << ',' << rest), ...);
        pending_ << '\n';
        flush_if_full();
    }

    /// Appends values to the row being written, separated by commas as row() separates them (a row of a
    /// point whose coordinates are counted at run time); end_row() ends it.
    template <class... Values>
    void cells(const Values&... values) {
        ((pending_ << (row_started_ ? "," : "") << values, row_started_ = true), ...);
    }
    void end_row() {
        pending_ << '\n';
        row_started_ = false;
        flush_if_full();
    }

    /// Writes every buffered row; on failure the file keeps only its complete rows and output_error is thrown.
    void flush() {
        if (fd_ < 0) return;
        const std::string data = pending_.str();
        pending_.str(std::string());
        std::size_t written = 0;
        while (written < data.size()) {
            const ssize_t n = ::write(fd_, data.data() + written, data.size() - written);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) {
                const int error = n < 0 ? errno : ENOSPC;
                // keep the rows written in full, cut the part of a row that made it to the file
                const std::size_t last_newline = written == 0 ? std::string::npos : data.rfind('\n', written - 1);
                const off_t keep = committed_ + (last_newline == std::string::npos ? 0 : off_t(last_newline + 1));
                if (::ftruncate(fd_, keep) == 0) committed_ = keep;
                discard();
                throw output_failure("writing", path_, error);
            }
            written += static_cast<std::size_t>(n);
        }
        committed_ += static_cast<off_t>(data.size());
        crc_ = static_cast<std::uint32_t>(
            ::crc32_z(crc_, reinterpret_cast<const Bytef*>(data.data()), static_cast<z_size_t>(data.size())));
    }

    /// Flushes and closes; throws output_error if either fails.
    void close() {
        if (fd_ < 0) return;
        flush();
        const int fd = std::exchange(fd_, -1);
        if (::close(fd) != 0) throw output_failure("closing", path_, errno);
    }

private:
    void flush_if_full() {
        if (static_cast<std::size_t>(pending_.tellp()) >= buffer_limit) flush();
    }
    void discard() {
        if (fd_ >= 0) ::close(std::exchange(fd_, -1));
    }

    std::filesystem::path path_;
    int fd_ = -1;
    off_t committed_ = 0;       ///< bytes of complete rows in the file
    std::uint32_t crc_ = 0;     ///< their CRC-32 (not kept after a failed write, which stops the run)
    bool row_started_ = false;  ///< cells() has begun a row that end_row() has not ended
    std::ostringstream pending_;
};

/// Writes `content` to `<path>.tmp`, then renames it over `path`; throws output_error naming the file.
inline void write_file_atomically(const std::filesystem::path& path, const std::string& content) {
    std::filesystem::path temporary = path;
    temporary += ".tmp";
    {
        row_file file(temporary);
        file.text(content);
        file.close();
    }
    if (std::rename(temporary.c_str(), path.c_str()) != 0) throw output_failure("renaming into", path, errno);
}

}  // namespace aancf_program
