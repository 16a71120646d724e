// cairn_consumer SCENE.pcd: cairn as a library from outside its source tree. Loads a labelled
// cloud (cairn::perception), fits it, estimates the support graph (cairn::reasoning), plans
// the clearing of the table and its grasp schedule (cairn::planner), and prints one line per
// stage. Exit 0 when every stage gave a result (a fitted object, a graph over them, a plan with
// steps and a schedule with actions), 1 when one did not, 2 for bad input.
#include <exception>
#include <iostream>

#include "cairn/core/error.h"
#include "cairn/perception/primitive_fitter.h"
#include "cairn/perception/scene_loader.h"
#include "cairn/planner/grasp_scheduler.h"
#include "cairn/planner/planning_scene.h"
#include "cairn/reasoning/removal_planner.h"
#include "cairn/reasoning/support_graph.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: cairn_consumer SCENE.pcd\n";
    return 2;
  }
  try {
    const cairn::perception::PointCloudScene cloud =
        cairn::perception::loadScene(argv[1], cairn::perception::SceneLoadOptions{});
    cairn::perception::FitterOptions fit;
    fit.seed = 1;
    const cairn::perception::ProbabilisticScene scene = cairn::perception::fitScene(cloud, fit);
    int fitted = 0;
    for (const cairn::perception::ObjectDistribution& o : scene.objects) fitted += o.fit ? 1 : 0;
    std::cout << "perception: " << fitted << " of " << scene.objects.size()
              << " objects fitted\n";

    cairn::reasoning::SupportGraphOptions graph_options;
    graph_options.samples = 50;
    const cairn::reasoning::SupportGraph graph =
        cairn::reasoning::estimateSupportGraph(scene, graph_options);
    std::cout << "reasoning: " << graph.edges.size() << " support edges over "
              << graph.objects.size() << " objects\n";

    cairn::reasoning::RemovalPlannerOptions removal;
    removal.hands = 2;
    const cairn::reasoning::RemovalPlan plan =
        cairn::reasoning::planRemoval(graph, cairn::reasoning::RemovalTask::clear(), removal);
    const cairn::planner::PlanningScene planning = cairn::planner::planningSceneFrom(scene);
    cairn::planner::GraspSchedulerOptions schedule_options;
    schedule_options.seed = 1;
    const cairn::planner::GraspSchedule schedule =
        cairn::planner::scheduleGrasps(planning, plan, schedule_options);
    std::cout << "planner: " << plan.steps.size() << " removal steps, "
              << schedule.actions.size() << " grasp actions, schedule "
              << (schedule.complete ? "complete" : "incomplete") << "\n";
    const bool ok = fitted > 0 && !graph.objects.empty() && !plan.steps.empty() &&
                    !schedule.actions.empty();
    return ok ? 0 : 1;
  } catch (const cairn::InputError& e) {
    std::cerr << "cairn_consumer: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "cairn_consumer: failed: " << e.what() << "\n";
    return 1;
  }
}
