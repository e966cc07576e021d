// Regression: the metrics and the verdict of every shipped paper scenario, as measured when they
// were last reviewed (docs/method.md has the full table). Runs are deterministic; the relative
// tolerance of 1e-6 only absorbs floating-point differences between compilers and optimization
// levels. A change that moves these numbers must update them here and in docs/method.md, and say
// why.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "controller_service/controller_setup.h"
#include "supervisor/inprocess_runner.h"
#include "supervisor/metrics.h"
#include "supervisor/run_config.h"
#include "supervisor/verdict.h"

namespace armloop::supervisor {
namespace {

struct Expected {
  const char* scenario;
  std::vector<double> rms;                  // rms_error per joint [rad]
  std::vector<double> max_after_transient;  // max_abs_error_after_transient per joint [rad]
  // In-process, against the scenario's own `expect`: every shipped scenario meets what it
  // declares (the paper's claims where its controller meets them, else what it reaches).
  VerdictStatus verdict = VerdictStatus::kOk;
};

const Expected kExpected[] = {
    {"arm3-payload-fixed_pid",
     {0.004257608728188148, 0.007929737658373844, 0.015183146196969654},
     {0.006600040523910389, 0.01053530494877497, 0.03697476199639205}},
    {"arm3-payload-neuro_ff",
     {0.0008380616935894204, 0.0020895826390668975, 0.003549092775215467},
     {0.0011680288547279982, 0.0036859990533445464, 0.00919420860232123}},
    {"arm3-payload-normalized",
     {0.002932749985334505, 0.007240898531907649, 0.010682273834964106},
     {0.0033728956294234447, 0.012107366942032072, 0.01743015966667749}},
    {"arm6-geared-payload-fixed_pid",
     {0.0005900173183213663, 0.0007896574071422297, 0.001069539587297813, 0.0014608477895078351,
      0.0021285797052626528, 0.002064637123724827},
     {0.000666900205399612, 0.0010333105592852387, 0.0023273223695493284, 0.005119849698632439,
      0.008946813480272375, 0.009641306403145755}},
    {"arm6-geared-payload-normalized",
     {0.0005565220532906621, 0.00072411695230102, 0.0009180686292120962, 0.001087067106329337,
      0.0013305538510145999, 0.0013872842651472834},
     {0.0007766065156686874, 0.0009797726067723167, 0.0018675275608611985, 0.003559046750648942,
      0.0061095252904776465, 0.00796237040496886}},
    {"unlearning-normalized",
     {0.003222638304463232, 0.002956436701058643},
     {0.019746797186262325, 0.018878126724582778}},
    {"arm6-payload-fixed_pid",
     {0.03833592134004403, 0.05284956474467721, 0.06871163390010428, 0.1088948456921568,
      0.20670275367533683, 0.4502575083545974},
     {0.09385370356684652, 0.1386863760056697, 0.1794401802505195, 0.2634816615134672,
      0.45006552283618106, 1.2419538188754038}},
    // Diverges (joint 3's rate beyond 200 rad/s at step 1256): the run stops there; issue 19.
    {"arm6-payload-normalized",
     {0.04421167323341744, 0.059991400215290785, 0.11264424680633571, 0.09506117767200897,
      0.1870542799727141, 0.397361747366594},
     {0.08234941089186987, 0.13256431156301113, 0.40169060737513673, 0.25430077680078256,
      0.4039098401601903, 0.8610942474097458},
     VerdictStatus::kDiverged},
    {"generalization-computed_torque",
     {4.9929480989538945e-05, 0.00011247802439970817},
     {9.5458555634087006e-05, 0.0002090811902443479}},
    {"generalization-fixed_pid-w10",
     {0.0053238377592453165, 0.0094085910310048263},
     {0.0080487622599290098, 0.0223152052046931}},
    {"generalization-fixed_pid",
     {0.00075600829422387906, 0.0014856353546268766},
     {0.0011114737139790165, 0.0035286384836555884}},
    {"generalization-neuro_ff",
     {0.00039854622091358506, 0.0007550776990938982},
     {0.0006038750872708887, 0.0011330425348302642}},
    {"generalization-normalized",
     {0.0023243547167351186, 0.003729886274457748},
     {0.004088703581630715, 0.007919155155380553}},
    {"generalization",
     {0.00075600829422054036, 0.0014856353606622638},
     {0.0011114737139646946, 0.0035286384987488484}},
    {"mismatch-computed_torque",
     {0.034273697145684096, 0.034278014939339761},
     {0.0001280463839967716, 0.00012760539706468954}},
    {"mismatch-fixed_pid-w10",
     {0.034624311473808712, 0.026305983360666797},
     {0.038973345222534039, 0.042985176716275636}},
    {"mismatch-fixed_pid",
     {0.024240855655443573, 0.018275937569599696},
     {0.0032375019632542301, 0.0030062208442026561}},
    {"mismatch-neuro_ff",
     {0.0332067902933375, 0.029378961966427006},
     {0.03287423685004609, 0.036302730872031064}},
    {"mismatch-normalized",  // the band stop rule (docs/method.md): no gain chatter
     {0.03474679422359935, 0.02470786945660498},
     {0.03414030992852668, 0.019816258742877513}},
    {"mismatch",
     {0.024240855655443573, 0.018275937569599696},
     {0.0032375019632542301, 0.0030062208442026561}},
    {"noisy-computed_torque",
     {0.013007383269264559, 0.018208333779745709},
     {0.021307740339059245, 0.036151594365186113}},
    {"noisy-fixed_pid-w10",
     {0.0053356122313604169, 0.0022666131170942074},
     {0.010587593961745689, 0.0055123491169018768}},
    {"noisy-fixed_pid",
     {0.00074653943454874134, 0.00036940890631532547},
     {0.0023939789686087815, 0.00089881912547151721}},
    {"noisy-neuro_ff",
     {0.0002104959202382981, 0.0002039713377033014},
     {0.0009151839927366012, 0.0007478908694779351}},
    {"noisy-normalized",
     {0.0016170796713086619, 0.001653528940634443},
     {0.0050353831258071816, 0.003448986874420523}},
    {"noisy",
     {0.0007465394341572316, 0.00036940889835135213},
     {0.0023939789503676437, 0.00089881916650380589}},
    {"nominal-computed_torque",
     {3.5658809856862706e-05, 7.0609825389307386e-05},
     {6.2676220628832269e-05, 0.00012771882993989347}},
    {"nominal-fixed_pid-w10",
     {0.0036997648439303578, 0.001701452075188709},
     {0.005860497299741696, 0.0026473256304934134}},
    {"nominal-fixed_pid",
     {0.00048167035365658016, 0.00026301285622394967},
     {0.00076202400175828799, 0.00036261632238820951}},
    {"nominal-neuro_ff",
     {0.00011926629858967467, 0.00016440275213909858},
     {0.00020450393812665446, 0.00029669610588101136}},
    {"nominal-normalized",
     {0.0013742170287215623, 0.001353236982078449},
     {0.0027337772976754326, 0.0021025991854839443}},
    {"nominal",
     {0.00048167035365656835, 0.00026301285622393276},
     {0.00076202400175828799, 0.00036261632238820951}},
    {"payload-computed_torque",
     {0.013013911108603003, 0.01822920556102884},
     {0.021254548578006793, 0.036119742871901783}},
    {"payload-fixed_pid-w10",
     {0.0053355293787506449, 0.0022664056663849754},
     {0.010582304985112811, 0.0055046402801583183}},
    {"payload-fixed_pid",
     {0.00074632219110018136, 0.00036926105836543977},
     {0.0023776345000796999, 0.00090255576381181868}},
    {"payload-neuro_ff",
     {0.00023056919143036198, 0.00019170815398293826},
     {0.0009316364308809347, 0.0004874941508383468}},
    {"payload-normalized",
     {0.0016174986690219973, 0.0016553012483867618},
     {0.005047114620981653, 0.0034817058371205967}},
    {"payload",
     {0.00074632219109919094, 0.00036926105833065504},
     {0.0023776345000796999, 0.00090255576381181868}},
};

constexpr double kRelTol = 1e-6;

class ShippedScenarioTest : public ::testing::TestWithParam<Expected> {};

TEST_P(ShippedScenarioTest, MetricsMatchTheReviewedValues) {
  const Expected& e = GetParam();
  const auto path = std::filesystem::path(ARMLOOP_SOURCE_DIR) / "supervisor" / "scenarios" /
                    (std::string(e.scenario) + ".textproto");
  const RunConfig cfg = load_scenario(path.string());
  ControllerSet controllers = controller::build_controllers(cfg, cfg.controllers);
  RunRecord record;
  InProcessOptions options;
  options.true_sensitivity = false;  // analysis only: no effect on the loop
  run_inprocess(cfg, controllers, record, options);
  const RunMetrics m = compute_metrics(cfg, record);
  ASSERT_EQ(m.joints.size(), e.rms.size());
  for (std::size_t i = 0; i < e.rms.size(); ++i) {
    EXPECT_NEAR(m.joints[i].rms_error, e.rms[i], kRelTol * e.rms[i]) << "joint " << i + 1;
    EXPECT_NEAR(m.joints[i].max_abs_error_after_transient, e.max_after_transient[i],
                kRelTol * e.max_after_transient[i])
        << "joint " << i + 1;
    EXPECT_TRUE(std::isfinite(m.joints[i].torque_total_variation));
  }
  const Verdict v = judge_run(cfg, record, m, RunTiming{}, RunEnd{});
  EXPECT_EQ(verdict_name(v.status), std::string(verdict_name(e.verdict))) << v.line();
}

INSTANTIATE_TEST_SUITE_P(Paper, ShippedScenarioTest, ::testing::ValuesIn(kExpected),
                         [](const ::testing::TestParamInfo<Expected>& param_info) {
                           std::string name = param_info.param.scenario;
                           for (char& c : name) {
                             if (c == '-') c = '_';
                           }
                           return name;
                         });

}  // namespace
}  // namespace armloop::supervisor
