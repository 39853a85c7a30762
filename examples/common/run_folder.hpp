#pragma once
/// @file run_folder.hpp
/// The output folder of one run. A folder that holds a run.json is a run folder: a new run refuses it (exit
/// status 2) unless --overwrite is given, which clears it first by removing the files a run writes (listed
/// in `run_folder::output_names`; other files are left alone). run.json is written when the run starts
/// (status "running") and replaced atomically at its end.
///
/// A run holds an advisory lock on its folder (flock(2) on the folder itself, so no file is added to it) for
/// as long as it runs: a second run into the same folder, with or without --overwrite, is refused (exit
/// status 2, naming the folder) instead of mixing its files with the first one's. The lock goes with the
/// process, however it ends.
///
///     aancf_program::run_folder::check_available("out/a", overwrite);   // throws usage_error (exit 2)
///     aancf_program::run_folder folder("out/a", overwrite);              // creates, locks, clears it
///     folder.write_report(report);                                       // out/a/run.json, atomically
#include <filesystem>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <system_error>

#include <nlohmann/json.hpp>

#include <cerrno>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "checked_output.hpp"

namespace aancf_program {

/// A bad option or an impossible combination of options: programs exit with status 2, before writing.
class usage_error : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

/// The text of a run.json: indented JSON; bytes of strings that are not UTF-8 (a folder name in another
/// encoding) are replaced by U+FFFD, so that the file is always valid JSON.
inline std::string report_text(const nlohmann::json& report) {
    return report.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

class run_folder {
public:
    /// The files a run writes into its folder (vtk/ holds the ParaView frames).
    static constexpr std::initializer_list<const char*> output_names = {
        "run.json",      "run.json.tmp",    "history.csv",       "events.csv",     "snapshots.csv",
        "curvature.csv", "shape.csv",       "probes.csv",        "checkpoint.bin", "checkpoint.bin.tmp",
        "result.json",   "result.json.tmp", "configuration.csv", "modes.csv"};  // aancf-run's own

    /// Throws usage_error if `folder` is not a folder, is the folder of a run that is still going, or holds a
    /// run.json and `overwrite` is false.
    static void check_available(const std::filesystem::path& folder, bool overwrite) {
        namespace fs = std::filesystem;
        std::error_code error;
        const auto status = fs::status(folder, error);
        if (fs::exists(status) && !fs::is_directory(status))
            throw usage_error("--out " + folder.string() + " exists and is not a folder");
        if (fs::is_directory(status)) {
            const int fd = lock(folder);  // only to see whether a run holds it
            if (fd >= 0) ::close(fd);
        }
        if (!overwrite && fs::exists(folder / "run.json", error))
            throw usage_error("--out " + folder.string() +
                              " holds an earlier run (run.json); --overwrite replaces it, or choose another --out");
    }

    /// Creates the folder and locks it, then clears the outputs of an earlier run from it if `overwrite` is set.
    /// Throws output_error if it cannot be created, usage_error if another run holds it.
    run_folder(std::filesystem::path folder, bool overwrite) : folder_(std::move(folder)) {
        namespace fs = std::filesystem;
        std::error_code error;
        fs::create_directories(folder_, error);
        if (error || !fs::is_directory(folder_))
            throw output_error("creating the folder " + folder_.string() +
                               " failed: " + (error ? error.message() : std::string("it is not a folder")));
        lock_ = lock(folder_);
        if (overwrite) clear();
    }
    run_folder(const run_folder&) = delete;
    run_folder& operator=(const run_folder&) = delete;
    ~run_folder() {
        if (lock_ >= 0) ::close(lock_);  // releases the lock
    }

    const std::filesystem::path& path() const { return folder_; }
    std::filesystem::path file(const std::string& name) const { return folder_ / name; }

    /// run.json, replaced atomically (run.json.tmp, then rename).
    void write_report(const nlohmann::json& report) const {
        write_file_atomically(file("run.json"), report_text(report));
    }

private:
    /// Locks `folder` for this process (flock, exclusive) and returns the descriptor that holds the lock, or
    /// -1 if the folder cannot be opened to lock it (a file system without locks: the run goes on
    /// unlocked); throws usage_error if another run holds it.
    static int lock(const std::filesystem::path& folder) {
        const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
        if (fd < 0) return -1;
        if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return fd;
        const int error = errno;
        ::close(fd);
        if (error == EWOULDBLOCK)
            throw usage_error("--out " + folder.string() +
                              " is the folder of a run that is still going (it holds the folder's lock); wait for "
                              "it to end, or choose another --out");
        return -1;
    }

    void clear() const {
        namespace fs = std::filesystem;
        std::error_code error;
        if (!fs::is_directory(folder_, error)) return;
        for (const char* name : output_names) remove(folder_ / name);
        const fs::path vtk = folder_ / "vtk";
        if (fs::is_directory(vtk, error)) {
            for (const auto& entry : fs::directory_iterator(vtk)) {
                const std::string name = entry.path().filename().string();
                const bool frame = name.rfind("cable", 0) == 0 &&
                                   (entry.path().extension() == ".vtp" || entry.path().extension() == ".pvd");
                if (frame) remove(entry.path());
            }
            fs::remove(vtk, error);  // only if it is empty now
        }
    }
    static void remove(const std::filesystem::path& path) {
        std::error_code error;
        std::filesystem::remove(path, error);
        if (error) throw output_error("removing " + path.string() + " (--overwrite) failed: " + error.message());
    }

    std::filesystem::path folder_;
    int lock_ = -1;  ///< the descriptor that holds the folder's lock (-1: none)
};

}  // namespace aancf_program
