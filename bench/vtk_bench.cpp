// Side-by-side reference: VTK's vtkClipClosedSurface on the same organ model and planes as
// BM_Cut_Geometry (bench-only, built when libvtk9-dev is installed).

#include <benchmark/benchmark.h>
#include <vtkCellArray.h>
#include <vtkClipClosedSurface.h>
#include <vtkNew.h>
#include <vtkPlane.h>
#include <vtkPlaneCollection.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include "cutaway/geometry/mesh.h"
#include "fixtures/organ_model.h"

using namespace cutaway;

namespace {

vtkSmartPointer<vtkPolyData> toPolyData(const geometry::Mesh& m) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (const auto& p : m.positions) points->InsertNextPoint(p.x(), p.y(), p.z());
  vtkNew<vtkCellArray> polys;
  for (const auto& t : m.triangles) {
    const vtkIdType ids[3] = {t[0], t[1], t[2]};
    polys->InsertNextCell(3, ids);
  }
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->SetPoints(points);
  pd->SetPolys(polys);
  return pd;
}

}  // namespace

static void BM_Cut_Geometry_VTK(benchmark::State& state) {
  // The same model as BM_Cut_Geometry: body plus vessels in one closed polydata.
  geometry::Mesh all = fixtures::lumpyBlob(1, 82);
  for (const auto& v : fixtures::vesselField(3, 118, 48, all)) all.append(v);
  auto input = toPolyData(all);
  int i = 0;
  vtkIdType outCells = 0;
  for (auto _ : state) {
    const double offset = -0.02 + 0.002 * (i++ % 10);
    const Vec3 n = Vec3(0.1, 0.2, 1.0);
    vtkNew<vtkPlane> plane;
    // VTK keeps the side its normal points to; Cutaway removes the positive side.
    plane->SetNormal(-n.x(), -n.y(), -n.z());
    const Vec3 origin = -offset / n.squaredNorm() * n;
    plane->SetOrigin(origin.x(), origin.y(), origin.z());
    vtkNew<vtkPlaneCollection> planes;
    planes->AddItem(plane);
    vtkNew<vtkClipClosedSurface> clip;
    clip->SetInputData(input);
    clip->SetClippingPlanes(planes);
    clip->Update();
    outCells = clip->GetOutput()->GetNumberOfCells();
    benchmark::DoNotOptimize(outCells);
  }
  state.counters["input_triangles"] = double(all.triangleCount());
  state.counters["output_cells"] = double(outCells);
}
BENCHMARK(BM_Cut_Geometry_VTK)->Unit(benchmark::kMillisecond);
