/* bench/mesh2obj: rewrites a mesh file (PLY, glTF, ...; anything assimp
 * reads) as Wavefront OBJ through assimp's own exporter, so Radiance's
 * obj2mesh can compile icgrid's generated meshes (the temple's PLY) into
 * the .rtm meshes its `mesh` primitive reads, for the comparison with rpict
 * (scenes/temple/radiance.sh).
 *   mesh2obj IN.ply OUT.obj */
#include <stdio.h>

#include <assimp/cexport.h>
#include <assimp/cimport.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: mesh2obj IN OUT.obj\n");
        return 2;
    }
    const struct aiScene *scene = aiImportFile(argv[1], aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
    if (!scene) {
        fprintf(stderr, "mesh2obj: %s: %s\n", argv[1], aiGetErrorString());
        return 2;
    }
    aiReturn r = aiExportScene(scene, "objnomtl", argv[2], 0);
    aiReleaseImport(scene);
    if (r != aiReturn_SUCCESS) {
        fprintf(stderr, "mesh2obj: cannot write %s: %s\n", argv[2], aiGetErrorString());
        return 1;
    }
    return 0;
}
