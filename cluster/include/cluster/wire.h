// cluster/wire.h: genomes and trial results as bytes for MPI messages (no MPI here, so it is testable alone).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "controller/layered_controller.h"
#include "evolution/task.h"

namespace cluster {

/// Appends fixed-size values to a byte buffer. Values are copied bit for bit (memcpy), so a double arrives
/// exactly as it left; both ends must share byte order and type sizes (checked at start-up: cluster::buildFingerprint compared by
/// MpiSession::disagreement).
class ByteWriter {
public:
    /// Appends the sizeof(T) bytes of a trivially copyable value.
    template <typename T>
    void put(const T& value);
    /// Appends `size` bytes from `data`.
    void putBytes(const void* data, std::size_t size);
    /// Everything written so far.
    const std::vector<char>& bytes() const { return m_bytes; }

private:
    std::vector<char> m_bytes;
};

/// Reads what a ByteWriter wrote, in order. Reading past the end throws common::Error naming `what`.
class ByteReader {
public:
    /// Reads `size` bytes at `data` (not owned); `what` names the message in errors ("genomes from rank 0").
    ByteReader(const char* data, std::size_t size, std::string what)
        : m_data(data), m_size(size), m_what(std::move(what))
    {}
    /// The next sizeof(T) bytes as a T (instantiated for the fixed-width integers and double).
    template <typename T>
    T get();
    bool atEnd() const { return m_offset == m_size; }            ///< everything has been read
    std::size_t remaining() const { return m_size - m_offset; }  ///< bytes not read yet

private:
    const char* m_data;
    std::size_t m_size;
    std::size_t m_offset = 0;
    std::string m_what;
};

/// Bytes per synapse on the wire: its weight as a double plus the plastic flag, sign, rule and rate index
/// as one byte each (lossless for any value the fields can hold).
inline constexpr std::size_t kSynapseBytes = sizeof(double) + 4;
/// Bytes per trial result: fitness and mean distance (doubles), three touch/collision counts and the counted
/// driving steps (int32), target.
inline constexpr std::size_t kTrialResultBytes = 2 * sizeof(double) + 4 * sizeof(std::int32_t) + 1;

/// Appends genomes [begin, end) of `genomes`. Layer shapes are not sent: they are the layout's (the receiver
/// knows it), and a genome whose shapes differ from `layout`'s throws (Controller::build would refuse it too).
/// Per genome: per layer the synapse count (uint32) and kSynapseBytes per synapse; then per connection layer
/// from, to (int32), the connection count (uint32) and per connection source, target (int32) and weight.
void putGenomes(ByteWriter& out, const controller::ControllerLayout& layout,
                const std::vector<controller::ControllerGenome>& genomes, std::size_t begin, std::size_t end);
/// Reads `count` genomes written by putGenomes against the same layout. Throws common::Error on a
/// truncated or inconsistent message.
std::vector<controller::ControllerGenome> getGenomes(ByteReader& in, const controller::ControllerLayout& layout,
                                                     std::size_t count);

/// Appends one trial result (kTrialResultBytes).
void putTrialResult(ByteWriter& out, const evolution::TrialResult& result);
/// Reads one trial result written by putTrialResult.
evolution::TrialResult getTrialResult(ByteReader& in);

// ---- inline definitions ---------------------------------------------------------------------------

template <typename T>
void ByteWriter::put(const T& value)
{
    static_assert(std::is_trivially_copyable_v<T>);
    putBytes(&value, sizeof(T));
}

}  // namespace cluster
