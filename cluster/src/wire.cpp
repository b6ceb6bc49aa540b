// cluster/src/wire.cpp: byte layouts of genomes and trial results (see wire.h).
#include "cluster/wire.h"

#include <cstring>
#include <type_traits>

#include "common/error.h"

namespace cluster {

void ByteWriter::putBytes(const void* data, std::size_t size)
{
    const char* bytes = static_cast<const char*>(data);
    m_bytes.insert(m_bytes.end(), bytes, bytes + size);
}

template <typename T>
T ByteReader::get()
{
    static_assert(std::is_trivially_copyable_v<T>);
    if (remaining() < sizeof(T))
        throw common::Error(m_what + ": message truncated at byte " + std::to_string(m_offset) + " of " +
                            std::to_string(m_size));
    T value;
    std::memcpy(&value, m_data + m_offset, sizeof(T));
    m_offset += sizeof(T);
    return value;
}

template double ByteReader::get<double>();
template std::int32_t ByteReader::get<std::int32_t>();
template std::uint32_t ByteReader::get<std::uint32_t>();
template std::int64_t ByteReader::get<std::int64_t>();
template std::uint64_t ByteReader::get<std::uint64_t>();
template std::uint8_t ByteReader::get<std::uint8_t>();
template std::int8_t ByteReader::get<std::int8_t>();

namespace {

// Bounds on counts read from a message, so a corrupt one fails with a message rather than a huge allocation.
constexpr std::uint32_t kMaxSynapses = 1u << 20;
constexpr std::uint32_t kMaxConnections = 1u << 20;
constexpr std::uint32_t kMaxConnectionLayers = 1024;

}  // namespace

void putGenomes(ByteWriter& out, const controller::ControllerLayout& layout,
                const std::vector<controller::ControllerGenome>& genomes, std::size_t begin, std::size_t end)
{
    for (std::size_t g = begin; g < end; ++g) {
        const controller::ControllerGenome& genome = genomes[g];
        if (genome.layers.size() != layout.layers.size())
            throw common::Error("genome " + std::to_string(g) + ": expected " + std::to_string(layout.layers.size()) +
                                " layers, got " + std::to_string(genome.layers.size()));
        for (std::size_t k = 0; k < genome.layers.size(); ++k) {
            const controller::LayerGenome& layer = genome.layers[k];
            if (!(layer.shape == layout.layers[k].shape))
                throw common::Error("genome " + std::to_string(g) + ", layer '" + layout.layers[k].name +
                                    "': shape differs from the layout's");
            out.put(static_cast<std::uint32_t>(layer.synapses.size()));
            for (const controller::SynapseGene& s : layer.synapses) {
                out.put(s.weight);
                out.put(static_cast<std::uint8_t>(s.plastic ? 1 : 0));
                out.put(s.sign);
                out.put(static_cast<std::uint8_t>(s.rule));
                out.put(s.rateIndex);
            }
        }
        out.put(static_cast<std::uint32_t>(genome.connectionLayers.size()));
        for (const controller::ConnectionLayer& c : genome.connectionLayers) {
            out.put(static_cast<std::int32_t>(c.fromLayer));
            out.put(static_cast<std::int32_t>(c.toLayer));
            out.put(static_cast<std::uint32_t>(c.connections.size()));
            for (const controller::Connection& k : c.connections) {
                out.put(static_cast<std::int32_t>(k.source));
                out.put(static_cast<std::int32_t>(k.target));
                out.put(k.weight);
            }
        }
    }
}

std::vector<controller::ControllerGenome> getGenomes(ByteReader& in, const controller::ControllerLayout& layout,
                                                     std::size_t count)
{
    std::vector<controller::ControllerGenome> genomes(count);
    for (controller::ControllerGenome& genome : genomes) {
        for (const controller::LayerSpec& spec : layout.layers) {
            controller::LayerGenome layer;
            layer.shape = spec.shape;
            const std::uint32_t synapses = in.get<std::uint32_t>();
            if (synapses > kMaxSynapses)
                throw common::Error("genome message: " + std::to_string(synapses) + " synapses");
            layer.synapses.resize(synapses);
            for (controller::SynapseGene& s : layer.synapses) {
                s.weight = in.get<double>();
                s.plastic = in.get<std::uint8_t>() != 0;
                s.sign = in.get<std::int8_t>();
                s.rule = static_cast<controller::PlasticRule>(in.get<std::uint8_t>());
                s.rateIndex = in.get<std::uint8_t>();
            }
            genome.layers.push_back(std::move(layer));
        }
        const std::uint32_t layers = in.get<std::uint32_t>();
        if (layers > kMaxConnectionLayers)
            throw common::Error("genome message: " + std::to_string(layers) + " connection layers");
        genome.connectionLayers.resize(layers);
        for (controller::ConnectionLayer& c : genome.connectionLayers) {
            c.fromLayer = in.get<std::int32_t>();
            c.toLayer = in.get<std::int32_t>();
            const std::uint32_t connections = in.get<std::uint32_t>();
            if (connections > kMaxConnections)
                throw common::Error("genome message: " + std::to_string(connections) + " connections");
            c.connections.resize(connections);
            for (controller::Connection& k : c.connections) {
                k.source = in.get<std::int32_t>();
                k.target = in.get<std::int32_t>();
                k.weight = in.get<double>();
            }
        }
    }
    return genomes;
}

void putTrialResult(ByteWriter& out, const evolution::TrialResult& result)
{
    out.put(result.fitness);
    out.put(result.meanDistance);
    out.put(static_cast<std::int32_t>(result.rightTouches));
    out.put(static_cast<std::int32_t>(result.wrongTouches));
    out.put(static_cast<std::int32_t>(result.collisions));
    out.put(static_cast<std::uint8_t>(result.target));
    out.put(static_cast<std::int32_t>(result.countedDriverSteps));
}

evolution::TrialResult getTrialResult(ByteReader& in)
{
    evolution::TrialResult result;
    result.fitness = in.get<double>();
    result.meanDistance = in.get<double>();
    result.rightTouches = in.get<std::int32_t>();
    result.wrongTouches = in.get<std::int32_t>();
    result.collisions = in.get<std::int32_t>();
    result.target = static_cast<sim::LightId>(in.get<std::uint8_t>());
    result.countedDriverSteps = in.get<std::int32_t>();
    return result;
}

}  // namespace cluster
