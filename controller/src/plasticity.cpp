// controller/src/plasticity.cpp: the Floreano-Mondada rules as pure functions (SPEC section 5).
#include "controller/plasticity.h"

#include <cmath>
#include <string>

#include "common/error.h"
#include "plastic_rules.h"

namespace controller {

void PlasticityConfig::validate() const
{
    if (!std::isfinite(weightScale) || weightScale <= 0.0 || weightScale > 10.0) {
        throw common::Error("plasticity.weightScale = " + std::to_string(weightScale) + " outside (0, 10]");
    }
    if (!std::isfinite(initialWeightMax) || initialWeightMax < 0.0 || initialWeightMax > 1.0) {
        throw common::Error("plasticity.initialWeightMax = " + std::to_string(initialWeightMax) + " outside [0, 1]");
    }
    if (activity != ActivityConvention::Raw && activity != ActivityConvention::Mapped) {
        throw common::Error("plasticity.activity: expected raw or mapped");
    }
}

double covarianceTerm(double pre, double post) { return detail::covTerm(pre, post); }

double plasticDelta(PlasticRule rule, double w, double pre, double post)
{
    switch (rule) {
    case PlasticRule::Hebb: return detail::hebbDelta(w, pre, post);
    case PlasticRule::Postsynaptic: return detail::postDelta(w, pre, post);
    case PlasticRule::Presynaptic: return detail::preDelta(w, pre, post);
    case PlasticRule::Covariance: return detail::covDelta(w, pre, post);
    }
    return 0.0;
}

double plasticUpdate(PlasticRule rule, double rate, double w, double pre, double post)
{
    return detail::applyDelta(w, rate, plasticDelta(rule, w, pre, post));
}

ActivityConvention parseActivityConvention(const std::string& text)
{
    if (text == "raw") return ActivityConvention::Raw;
    if (text == "mapped") return ActivityConvention::Mapped;
    throw common::Error("activity convention '" + text + "': expected raw or mapped");
}

const char* toString(ActivityConvention convention)
{
    switch (convention) {
    case ActivityConvention::Raw: return "raw";
    case ActivityConvention::Mapped: return "mapped";
    }
    return "?";
}

}  // namespace controller
