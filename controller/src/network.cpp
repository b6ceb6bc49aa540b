// controller/src/network.cpp: decoding a layer genome into weight matrices, and the per-step kernel.
#include "controller/network.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "plastic_rules.h"
#include "tanh.h"

namespace controller {

namespace {

using detail::PlasticSynapse;
using detail::SynapseMatrix;

/// Fills one synapse matrix (rows = targets, cols = sources) from genes [offset, offset + rows * cols),
/// which are ordered row-major by target unit, then source unit (genome.h).
SynapseMatrix decodeMatrix(const LayerGenome& genome, int offset, int rows, int cols, double weightScale)
{
    SynapseMatrix m;
    m.fixedWeight = Eigen::MatrixXd::Zero(rows, cols);
    m.plasticMask = Eigen::MatrixXd::Zero(rows, cols);

    std::array<std::vector<PlasticSynapse>, 4> byRule;
    for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < cols; ++c) {
            const SynapseGene& g = genome.synapses[static_cast<std::size_t>(offset + r * cols + c)];
            const double signScale = static_cast<double>(g.sign) * weightScale;
            const double rate = kLearningRates[g.rateIndex];
            if (!g.plastic) {
                m.fixedWeight(r, c) = g.weight;
                continue;
            }
            m.plasticMask(r, c) = 1.0;
            m.anyPlastic = true;
            const PlasticSynapse p{c * rows + r, r, c, rate, signScale};
            m.plastic.push_back(p);
            if (rate != 0.0) byRule[static_cast<std::size_t>(g.rule)].push_back(p);
        }
    }
    // Grouping by rule lets the update loop run one branch-free loop per rule; each synapse's update
    // depends only on its own w, so the order does not change the result.
    m.ruleBegin[0] = 0;
    for (std::size_t r = 0; r < byRule.size(); ++r) {
        m.updates.insert(m.updates.end(), byRule[r].begin(), byRule[r].end());
        m.ruleBegin[r + 1] = static_cast<int>(m.updates.size());
    }
    return m;
}

/// v = tanh(v), elementwise; a separate loop so that it vectorises (with -fno-trapping-math).
void tanhInPlace(double* __restrict v, int n)
{
    for (int i = 0; i < n; ++i) v[i] = detail::tanh(v[i]);
}

/// out = eff * in (no tanh) for a compile-time row count: the accumulators stay in registers. Sums run
/// over the columns in order, exactly as in the generic loop below.
template <int Rows>
void matVecFixed(const double* eff, int cols, const double* in, double* out)
{
    double acc[Rows] = {};
    for (int c = 0; c < cols; ++c) {
        const double x = in[c];
        const double* column = eff + c * Rows;
        for (int r = 0; r < Rows; ++r) acc[r] += column[r] * x;
    }
    for (int r = 0; r < Rows; ++r) out[r] = acc[r];
}

/// out = eff * in, eff column-major rows x cols; small row counts use the unrolled kernels.
void matVec(const double* eff, int rows, int cols, const double* in, double* out)
{
    switch (rows) {
    case 1: matVecFixed<1>(eff, cols, in, out); return;
    case 2: matVecFixed<2>(eff, cols, in, out); return;
    case 3: matVecFixed<3>(eff, cols, in, out); return;
    case 4: matVecFixed<4>(eff, cols, in, out); return;
    case 6: matVecFixed<6>(eff, cols, in, out); return;
    case 8: matVecFixed<8>(eff, cols, in, out); return;
    default: break;
    }
    for (int r = 0; r < rows; ++r) out[r] = 0.0;
    for (int c = 0; c < cols; ++c) {
        const double x = in[c];
        const double* column = eff + c * rows;
        for (int r = 0; r < rows; ++r) out[r] += column[r] * x;
    }
}

/// out = tanh(eff * in + injection); the injection is zeroed after use. eff is column-major rows x cols.
void forwardLayer(const double* eff, int rows, int cols, const double* in, double* injection, double* out)
{
    matVec(eff, rows, cols, in, out);
    for (int r = 0; r < rows; ++r) {
        out[r] += injection[r];
        injection[r] = 0.0;
    }
    tanhInPlace(out, rows);
}

/// eff = signScale * w at every plastic synapse (fixed entries were set once by makeState).
void refreshEffective(const SynapseMatrix& m, const double* w, double* eff)
{
    for (const PlasticSynapse& p : m.plastic) eff[p.index] = p.signScale * w[p.index];
}

/// w <- clamp(w + rate * Δw, 0, 1) for every plastic synapse with a non-zero rate, and its effective
/// weight eff = signScale * w for the next step. `scratch` holds at
/// least as many entries as there are covariance synapses.
void updateLayer(const SynapseMatrix& m, double* w, double* eff, const double* pre, const double* post, double* scratch)
{
    const PlasticSynapse* u = m.updates.data();
    for (int i = m.ruleBegin[0]; i < m.ruleBegin[1]; ++i) {
        const PlasticSynapse& p = u[i];
        const double wi = w[p.index];
        const double wn = detail::applyDelta(wi, p.rate, detail::hebbDelta(wi, pre[p.col], post[p.row]));
        w[p.index] = wn;
        eff[p.index] = p.signScale * wn;
    }
    for (int i = m.ruleBegin[1]; i < m.ruleBegin[2]; ++i) {
        const PlasticSynapse& p = u[i];
        const double wi = w[p.index];
        const double wn = detail::applyDelta(wi, p.rate, detail::postDelta(wi, pre[p.col], post[p.row]));
        w[p.index] = wn;
        eff[p.index] = p.signScale * wn;
    }
    for (int i = m.ruleBegin[2]; i < m.ruleBegin[3]; ++i) {
        const PlasticSynapse& p = u[i];
        const double wi = w[p.index];
        const double wn = detail::applyDelta(wi, p.rate, detail::preDelta(wi, pre[p.col], post[p.row]));
        w[p.index] = wn;
        eff[p.index] = p.signScale * wn;
    }
    // Covariance: gather the tanh arguments, take tanh in one vectorisable pass, then apply
    // (the same F as detail::covTerm, so the result equals plasticDelta's bit for bit).
    const int covBegin = m.ruleBegin[3];
    const int covCount = m.ruleBegin[4] - covBegin;
    for (int i = 0; i < covCount; ++i) {
        const PlasticSynapse& p = u[covBegin + i];
        scratch[i] = detail::covArgument(pre[p.col], post[p.row]);
    }
    tanhInPlace(scratch, covCount);
    for (int i = 0; i < covCount; ++i) {
        const PlasticSynapse& p = u[covBegin + i];
        const double wi = w[p.index];
        const double wn = detail::applyDelta(wi, p.rate, detail::covDeltaFromTerm(wi, scratch[i]));
        w[p.index] = wn;
        eff[p.index] = p.signScale * wn;
    }
}

/// Mapped convention: a tanh activity v read as (v + 1) / 2.
void mapUnits(const Eigen::VectorXd& units, Eigen::VectorXd& mapped)
{
    for (Eigen::Index i = 0; i < units.size(); ++i) mapped[i] = 0.5 * (units[i] + 1.0);
}

}  // namespace

Network Network::decode(const LayerGenome& genome, const PlasticityConfig& plasticity, std::uint64_t signedInputs)
{
    validateGenome(genome);
    plasticity.validate();
    Network net;
    net.m_shape = genome.shape;
    net.m_plasticity = plasticity;
    net.m_signedInputs = signedInputs;
    const int n = net.inputSize();
    const LayerShape& s = genome.shape;
    if (s.hidden > 0) {
        net.m_first = decodeMatrix(genome, 0, s.hidden, n, plasticity.weightScale);
        net.m_second = decodeMatrix(genome, s.hidden * n, s.outputs, s.hidden, plasticity.weightScale);
    } else {
        net.m_first = decodeMatrix(genome, 0, s.outputs, n, plasticity.weightScale);
        net.m_second = decodeMatrix(genome, 0, 0, 0, plasticity.weightScale);
    }
    return net;
}

double unitTanh(double z) { return detail::tanh(z); }

int Network::inputSize() const { return m_shape.inputs + (m_shape.bias ? 1 : 0); }

NetworkState makeState(const Network& net)
{
    const LayerShape& s = net.shape();
    const Eigen::Index n = net.inputSize();
    NetworkState st;
    st.input = Eigen::VectorXd::Zero(n);
    if (s.bias) st.input[n - 1] = 1.0;
    st.hidden = Eigen::VectorXd::Zero(s.hidden);
    st.output = Eigen::VectorXd::Zero(s.outputs);
    st.firstW = Eigen::MatrixXd::Zero(net.m_first.fixedWeight.rows(), net.m_first.fixedWeight.cols());
    st.secondW = Eigen::MatrixXd::Zero(net.m_second.fixedWeight.rows(), net.m_second.fixedWeight.cols());
    st.hiddenInjection = Eigen::VectorXd::Zero(s.hidden);
    st.outputInjection = Eigen::VectorXd::Zero(s.outputs);
    // Plastic entries of fixedWeight are 0, so this is fixed + signScale * w for w = 0.
    st.firstEff = net.m_first.fixedWeight;
    st.secondEff = net.m_second.fixedWeight;
    st.rulePre = Eigen::VectorXd::Zero(n);
    st.ruleMid = Eigen::VectorXd::Zero(s.hidden);
    st.rulePost = Eigen::VectorXd::Zero(s.outputs);
    const auto covCount = [](const SynapseMatrix& m) { return m.ruleBegin[4] - m.ruleBegin[3]; };
    st.covScratch = Eigen::VectorXd::Zero(std::max(covCount(net.m_first), covCount(net.m_second)));
    return st;
}

void resetLife(const Network& net, NetworkState& state, common::Rng& rng)
{
    const double wMax = net.plasticity().initialWeightMax;
    auto draw = [&](const SynapseMatrix& m, Eigen::MatrixXd& w) {
        for (Eigen::Index r = 0; r < m.plasticMask.rows(); ++r) {
            for (Eigen::Index c = 0; c < m.plasticMask.cols(); ++c) {
                const double u = rng.uniform(0.0, wMax);  // drawn for every synapse: see network.h
                w(r, c) = m.plasticMask(r, c) != 0.0 ? u : 0.0;
            }
        }
    };
    draw(net.m_first, state.firstW);
    draw(net.m_second, state.secondW);
    state.input.setZero();
    if (net.shape().bias) state.input[state.input.size() - 1] = 1.0;
    state.hidden.setZero();
    state.output.setZero();
    state.hiddenInjection.setZero();
    state.outputInjection.setZero();
    refreshEffectiveWeights(net, state);
}

void refreshEffectiveWeights(const Network& net, NetworkState& state)
{
    state.firstEff = net.m_first.fixedWeight;
    state.secondEff = net.m_second.fixedWeight;
    refreshEffective(net.m_first, state.firstW.data(), state.firstEff.data());
    refreshEffective(net.m_second, state.secondW.data(), state.secondEff.data());
}

void step(const Network& net, NetworkState& state, std::span<const double> inputs)
{
    const LayerShape& s = net.shape();
    const int n = net.inputSize();
    assert(state.input.size() == n);
    assert(static_cast<int>(inputs.size()) == s.inputs);
    for (int i = 0; i < s.inputs; ++i) state.input[i] = inputs[i];
    // The bias entry (last) was set to 1 by makeState / resetLife and is never overwritten.

    if (s.hidden > 0) {
        forwardLayer(state.firstEff.data(), s.hidden, n, state.input.data(), state.hiddenInjection.data(),
                     state.hidden.data());
        forwardLayer(state.secondEff.data(), s.outputs, s.hidden, state.hidden.data(), state.outputInjection.data(),
                     state.output.data());
    } else {
        forwardLayer(state.firstEff.data(), s.outputs, n, state.input.data(), state.outputInjection.data(),
                     state.output.data());
    }
    if (!net.anyPlastic()) return;

    // Activities as the rules read them. Raw: the values themselves. Mapped: tanh units and signed
    // inputs by (v + 1) / 2; unsigned inputs (sensors, contacts, conditional, the bias) unchanged.
    const double* pre = state.input.data();
    const double* mid = state.hidden.data();
    const double* post = state.output.data();
    if (net.plasticity().activity == ActivityConvention::Mapped) {
        const std::uint64_t signedMask = net.signedInputs();
        for (int i = 0; i < n; ++i) {
            const double v = state.input[i];
            const bool isSigned = i < s.inputs && i < 64 && ((signedMask >> i) & 1U) != 0;
            state.rulePre[i] = isSigned ? 0.5 * (v + 1.0) : v;
        }
        mapUnits(state.hidden, state.ruleMid);
        mapUnits(state.output, state.rulePost);
        pre = state.rulePre.data();
        mid = state.ruleMid.data();
        post = state.rulePost.data();
    }
    if (s.hidden > 0) {
        updateLayer(net.m_first, state.firstW.data(), state.firstEff.data(), pre, mid, state.covScratch.data());
        updateLayer(net.m_second, state.secondW.data(), state.secondEff.data(), mid, post, state.covScratch.data());
    } else {
        updateLayer(net.m_first, state.firstW.data(), state.firstEff.data(), pre, post, state.covScratch.data());
    }
}

std::optional<double> meanPlasticWeight(const Network& net, const NetworkState& state)
{
    // Column-major over each matrix, first layer then second: the summation order replay's traces were
    // written with.
    double sum = 0.0;
    int count = 0;
    const auto add = [&](const SynapseMatrix& m, const Eigen::MatrixXd& w) {
        if (!m.anyPlastic) return;
        for (Eigen::Index i = 0; i < m.plasticMask.size(); ++i) {
            if (m.plasticMask(i) != 0.0) {
                sum += w(i);
                ++count;
            }
        }
    };
    add(net.m_first, state.firstW);
    add(net.m_second, state.secondW);
    if (count == 0) return std::nullopt;
    return sum / count;
}

std::vector<int> plasticSynapseOffsets(const Network& net, int layer)
{
    std::vector<int> offsets;
    if (layer != 0 && layer != 1) return offsets;
    const SynapseMatrix& m = layer == 0 ? net.m_first : net.m_second;
    for (Eigen::Index i = 0; i < m.plasticMask.size(); ++i)
        if (m.plasticMask(i) != 0.0) offsets.push_back(static_cast<int>(i));
    return offsets;
}

}  // namespace controller
