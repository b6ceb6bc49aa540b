// controller/paper_layouts.h: the paper's four controllers as layouts (SPEC sections 1 and 8), loaded from the
// layout files assets/layouts/*.json that the binary embeds.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "controller/layered_controller.h"

namespace controller {

/// The paper layouts' names (what paperLayout looks up; a stage's controller names one, evolution/experiment.h).
inline constexpr const char* kMonoLayout = "mono";        ///< Mono-9, one layer
inline constexpr const char* kL1Layout = "L1";            ///< L1 alone
inline constexpr const char* kL1L2Layout = "L1+L2";       ///< L1 and L2
inline constexpr const char* kL1L2L3Layout = "L1+L2+L3";  ///< L1, L2 and L3
/// Every paper layout's name, in the order errors list them.
inline constexpr std::array<const char*, 4> kPaperLayoutNames{kMonoLayout, kL1Layout, kL1L2Layout, kL1L2L3Layout};

/// The paper layouts' layer names (LayerSpec::name): what frozen lists, lesions, layer files and base layers name.
inline constexpr const char* kMonoLayer = "mono";              ///< Mono-9's one layer
inline constexpr const char* kPhototaxisLayer = "phototaxis";  ///< L1, conditional phototaxis
inline constexpr const char* kAvoidanceLayer = "avoidance";    ///< L2, obstacle avoidance
inline constexpr const char* kLearningLayer = "learning";      ///< L3, learning which light is the target

/// The external input vector every paper layout reads, in this order (SPEC section 4).
enum ExternalInput : int {
    kLightA = 0,
    kLightB = 1,
    kIrLeft = 2,
    kIrCentre = 3,
    kIrRight = 4,
    kContactA = 5,
    kContactB = 6,
    kFeedback = 7,
    kConditional = 8,
    kExternalInputCount = 9,
};

/// Options that change the paper layouts (SPEC A2, A3, A4, A5, A7).
struct PaperLayoutOptions {
    bool monoConditionalInFeedbackSlot = false;  ///< E1c/E1d/E2: slot 7 reads the conditional input (A7)
    bool l2Bias = true;                          ///< A2
    int l2Hidden = 0;                            ///< A3
    SynapseKind l3Kind = SynapseKind::Hybrid;    ///< A4
    SynapseKind monoKind = SynapseKind::Hybrid;  ///< E1
    /// A5: how L1 reads L3's output (any input reading a higher layer's). Raw here, what code that builds a layout
    /// without saying (reference controllers, the task check) and every file written before the option mean; an
    /// experiment file without the key takes SPEC v3's binary (storage/experiment_file.h).
    ConditionalReading conditionalReading = ConditionalReading::Raw;
};

/// Mono-9: 8 external inputs (light A, B, IR l/c/r, contact A, B, feedback or conditional) + bias = the
/// paper's nine / 6 / 2 (A1): 9 * 6 + 6 * 2 = 66 synapses.
ControllerLayout monoLayout(const PaperLayoutOptions& options = {});
/// L1 alone: light A, light B, conditional + bias / 3 / 2, fixed.
ControllerLayout l1Layout(const PaperLayoutOptions& options = {});
/// L1 + L2 (IR l/c/r + bias / 0 / 3, fixed), L2's output 2 gates the wheels.
ControllerLayout l1l2Layout(const PaperLayoutOptions& options = {});
/// L1 + L2 + L3 (feedback, contact A, B + bias / 2 / 1, hybrid); L3's output is L1's conditional input.
ControllerLayout l1l2l3Layout(const PaperLayoutOptions& options = {});

/// An embedded layout (controller/layout_definition.h) with `options` applied to its layers named avoidance (A2, A3),
/// learning (A4) and mono (E1), and the conditional reading (A5) to every input reading a higher layer's signal;
/// "mono" with monoConditionalInFeedbackSlot is "mono-conditional" (A7). What every paper layout function returns;
/// a layout from a user's file is taken as written, without options but the conditional reading (stage_plan.h).
ControllerLayout embeddedLayoutWithOptions(const std::string& name, const PaperLayoutOptions& options = {});

/// Looks a layout up by name (one of kPaperLayoutNames), for names that come from a user or a file; code that
/// knows its layout calls the function (l1l2Layout(), ...). Throws common::Error listing the names.
ControllerLayout paperLayout(const std::string& name, const PaperLayoutOptions& options = {});
/// kPaperLayoutNames as strings.
std::vector<std::string> paperLayoutNames();

}  // namespace controller
