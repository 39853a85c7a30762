#pragma once
/// @file state_stream.hpp
/// A binary stream of the values a checkpoint holds (docs/CHECKPOINT.md): every number is written
/// bitwise in little-endian byte order (a double as its 64-bit pattern, so a restart gets the very same
/// value), a size or count as an unsigned 64-bit integer, a vector as its length and then its elements.
/// The reader checks every read against the bytes that remain, and every length against what such a
/// length can need, and throws state_stream_error naming what it was reading: a truncated or corrupt
/// stream is refused, never read past its end, and never makes a huge allocation.
///
/// Every part of a checkpoint writes its own state through it, by the one state protocol of
/// adaptivity/policy_state.hpp (`save_state(state_writer&) const` / `load_state(state_reader&)`): the
/// stateful adaptivity policies and the adaptive driver, the stepper (hht_index3), the simulation and the
/// programs' monitors.
///
///     aancf::state_writer out;
///     out.write_double(t);  out.write_vector(q);  out.write_size(ids.size());
///     aancf::state_reader in(out.bytes(), "checkpoint");
///     double t = in.read_double("t");  Eigen::VectorXd q = in.read_vector("q");
///     in.expect_end();
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace aancf {

/// A truncated or inconsistent state stream; the message names what was being read.
class state_stream_error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class state_writer {
public:
    void write_u64(std::uint64_t v) {
        for (int k = 0; k < 8; ++k) bytes_.push_back(static_cast<char>((v >> (8 * k)) & 0xffu));
    }
    void write_u32(std::uint32_t v) {
        for (int k = 0; k < 4; ++k) bytes_.push_back(static_cast<char>((v >> (8 * k)) & 0xffu));
    }
    void write_size(std::size_t v) { write_u64(static_cast<std::uint64_t>(v)); }
    void write_bool(bool v) { bytes_.push_back(v ? char(1) : char(0)); }
    void write_double(double v) {
        std::uint64_t bits;
        std::memcpy(&bits, &v, sizeof bits);
        write_u64(bits);
    }
    void write_string(const std::string& s) {
        write_size(s.size());
        bytes_.append(s);
    }
    void write_vector(const Eigen::VectorXd& v) {
        write_size(static_cast<std::size_t>(v.size()));
        for (Eigen::Index i = 0; i < v.size(); ++i) write_double(v(i));
    }
    void write_doubles(const std::vector<double>& v) {
        write_size(v.size());
        for (double x : v) write_double(x);
    }
    /// Appends the bytes of another writer as they are (unframed: their reader must know where they end).
    void write_bytes(const std::string& bytes) { bytes_.append(bytes); }
    /// The bytes written so far.
    const std::string& bytes() const { return bytes_; }

private:
    std::string bytes_;
};

class state_reader {
public:
    /// Reads `bytes` (not copied: they must outlive the reader); `what` names the stream in messages.
    state_reader(const std::string& bytes, std::string what)
        : data_(bytes.data()), size_(bytes.size()), what_(std::move(what)) {}

    std::uint64_t read_u64(const char* name) {
        need(8, name);
        std::uint64_t v = 0;
        for (int k = 0; k < 8; ++k) v |= std::uint64_t(static_cast<unsigned char>(data_[position_ + k])) << (8 * k);
        position_ += 8;
        return v;
    }
    std::uint32_t read_u32(const char* name) {
        need(4, name);
        std::uint32_t v = 0;
        for (int k = 0; k < 4; ++k) v |= std::uint32_t(static_cast<unsigned char>(data_[position_ + k])) << (8 * k);
        position_ += 4;
        return v;
    }
    /// A size or count, refused above `limit`.
    std::size_t read_size(const char* name, std::uint64_t limit = std::uint64_t(1) << 40) {
        const std::uint64_t v = read_u64(name);
        if (v > limit) fail(std::string(name) + " is " + std::to_string(v) + ", more than " + std::to_string(limit));
        return static_cast<std::size_t>(v);
    }
    bool read_bool(const char* name) {
        need(1, name);
        const auto v = static_cast<unsigned char>(data_[position_++]);
        if (v > 1) fail(std::string(name) + " is not a boolean (byte " + std::to_string(v) + ")");
        return v == 1;
    }
    double read_double(const char* name) {
        const std::uint64_t bits = read_u64(name);
        double v;
        std::memcpy(&v, &bits, sizeof v);
        return v;
    }
    std::string read_string(const char* name) {
        const std::size_t n = read_count(name, 1);
        std::string s(data_ + position_, n);
        position_ += n;
        return s;
    }
    Eigen::VectorXd read_vector(const char* name) {
        const std::size_t n = read_count(name, 8);
        Eigen::VectorXd v(static_cast<Eigen::Index>(n));
        for (std::size_t i = 0; i < n; ++i) v(static_cast<Eigen::Index>(i)) = read_double(name);
        return v;
    }
    std::vector<double> read_doubles(const char* name) {
        const std::size_t n = read_count(name, 8);
        std::vector<double> v(n);
        for (double& x : v) x = read_double(name);
        return v;
    }
    /// A count of records of at least `record_bytes` bytes each, refused if they cannot fit in the bytes that
    /// remain after it (a corrupt length never allocates more than the stream holds).
    std::size_t read_count(const char* name, std::size_t record_bytes) {
        const std::uint64_t v = read_u64(name);  // read first: the limit is what remains after the count
        if (v > remaining() / (record_bytes ? record_bytes : 1))
            fail(std::string(name) + ": " + std::to_string(v) + " entries of " + std::to_string(record_bytes) +
                 " bytes do not fit in the " + std::to_string(remaining()) + " bytes left");
        return static_cast<std::size_t>(v);
    }

    std::size_t remaining() const { return size_ - position_; }
    /// The bytes read so far.
    std::size_t position() const { return position_; }
    /// Throws unless every byte was read.
    void expect_end() const {
        if (position_ != size_) fail(std::to_string(size_ - position_) + " bytes are left over after the last value");
    }
    [[noreturn]] void fail(const std::string& message) const {
        throw state_stream_error(what_ + ": " + message + " (at byte " + std::to_string(position_) + ")");
    }

private:
    void need(std::size_t n, const char* name) const {
        if (size_ - position_ < n)
            fail(std::string("truncated: ") + name + " needs " + std::to_string(n) + " bytes, " +
                 std::to_string(size_ - position_) + " left");
    }

    const char* data_;
    std::size_t size_;
    std::size_t position_ = 0;
    std::string what_;
};

}  // namespace aancf
