#include "write_3mf.h"

#include <cstdio>
#include <stdexcept>

#include <Model/COM/NMR_DLLInterfaces.h>

namespace chopper {

namespace {

using namespace NMR;

void check(LIB3MFRESULT r, const char* what, const std::string& path) {
  if (r != LIB3MF_OK)
    throw std::runtime_error(path + ": 3MF " + what + " failed (lib3mf error " + std::to_string(r) +
                             ")");
}

/// Releases a lib3mf handle when it goes out of scope.
struct Handle {
  PLib3MFBase* p = nullptr;
  ~Handle() {
    if (p) lib3mf_release(p);
  }
};

/// lib3mf stamps every object, item and the build with a random UUID; numbered ones keep the file
/// byte-identical from run to run.
std::string numbered_uuid(size_t n) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "00000000-0000-4000-8000-%012zu", n);
  return buf;
}

}  // namespace

void write_3mf(const std::string& path, const std::vector<NamedMesh>& objects) {
  Handle model;
  check(lib3mf_createmodel(&model.p), "model", path);
  check(lib3mf_model_setunit(model.p, MODELUNIT_MILLIMETER), "unit", path);
  size_t uuids = 0;
  check(lib3mf_model_setbuilduuidutf8(model.p, numbered_uuid(uuids++).c_str()), "build UUID", path);
  for (const NamedMesh& o : objects) {
    Handle mesh;
    check(lib3mf_model_addmeshobject(model.p, &mesh.p), "mesh object", path);
    check(lib3mf_object_setnameutf8(mesh.p, o.name.c_str()), "name", path);
    check(lib3mf_object_setuuidutf8(mesh.p, numbered_uuid(uuids++).c_str()), "object UUID", path);
    std::vector<MODELMESHVERTEX> v(o.mesh->vertices.size());
    for (size_t i = 0; i < v.size(); ++i) {
      const vdbops::Vec3 p = o.mesh->vertices[i] + o.offset;
      v[i].m_fPosition[0] = float(p.x);
      v[i].m_fPosition[1] = float(p.y);
      v[i].m_fPosition[2] = float(p.z);
    }
    std::vector<MODELMESHTRIANGLE> t(o.mesh->triangles.size());
    for (size_t i = 0; i < t.size(); ++i)
      for (int k = 0; k < 3; ++k) t[i].m_nIndices[k] = o.mesh->triangles[i][k];
    check(
        lib3mf_meshobject_setgeometry(mesh.p, v.data(), DWORD(v.size()), t.data(), DWORD(t.size())),
        "geometry", path);
    Handle item;
    check(lib3mf_model_addbuilditem(model.p, mesh.p, nullptr, &item.p), "build item", path);
    check(lib3mf_builditem_setuuidutf8(item.p, numbered_uuid(uuids++).c_str()), "item UUID", path);
  }
  Handle writer;
  check(lib3mf_model_querywriter(model.p, "3mf", &writer.p), "writer", path);
  check(lib3mf_writer_writetofileutf8(writer.p, path.c_str()), "write", path);
}

std::vector<Read3mfObject> read_3mf_objects(const std::string& path) {
  Handle model;
  check(lib3mf_createmodel(&model.p), "model", path);
  Handle reader;
  check(lib3mf_model_queryreader(model.p, "3mf", &reader.p), "reader", path);
  check(lib3mf_reader_readfromfileutf8(reader.p, path.c_str()), "read", path);
  Handle it;
  check(lib3mf_model_getmeshobjects(model.p, &it.p), "mesh objects", path);
  std::vector<Read3mfObject> out;
  BOOL more = false;
  while (lib3mf_resourceiterator_movenext(it.p, &more) == LIB3MF_OK && more) {
    PLib3MFModelResource* res = nullptr;
    check(lib3mf_resourceiterator_getcurrent(it.p, &res), "resource", path);
    Handle mesh{res};
    Read3mfObject o;
    ULONG need = 0;
    lib3mf_object_getnameutf8(mesh.p, nullptr, 0, &need);
    std::string name(need + 1, '\0');
    lib3mf_object_getnameutf8(mesh.p, name.data(), ULONG(name.size()), &need);
    o.name = name.c_str();
    DWORD nv = 0, nt = 0;
    check(lib3mf_meshobject_getvertexcount(mesh.p, &nv), "vertex count", path);
    check(lib3mf_meshobject_gettrianglecount(mesh.p, &nt), "triangle count", path);
    std::vector<MODELMESHVERTEX> v(nv);
    std::vector<MODELMESHTRIANGLE> t(nt);
    check(lib3mf_meshobject_getvertices(mesh.p, v.data(), nv, nullptr), "vertices", path);
    check(lib3mf_meshobject_gettriangleindices(mesh.p, t.data(), nt, nullptr), "triangles", path);
    o.vertices = nv;
    o.triangles = nt;
    for (const auto& f : t) {
      const float* a = v[f.m_nIndices[0]].m_fPosition;
      const float* b = v[f.m_nIndices[1]].m_fPosition;
      const float* c = v[f.m_nIndices[2]].m_fPosition;
      o.volume_mm3 += (double(a[0]) * (double(b[1]) * c[2] - double(b[2]) * c[1]) -
                       double(a[1]) * (double(b[0]) * c[2] - double(b[2]) * c[0]) +
                       double(a[2]) * (double(b[0]) * c[1] - double(b[1]) * c[0])) /
                      6.0;
    }
    out.push_back(o);
  }
  return out;
}

}  // namespace chopper
