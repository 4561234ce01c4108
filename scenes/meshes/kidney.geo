// Kidney-like organ for softcut's scenes and experiments (SI units, metres).
// A bean: an ellipsoid 11 x 6 x 4 cm with the hilum carved out of its concave side by a sphere.
// Regenerate kidney.msh with:  gmsh -3 -format msh41 -o kidney.msh kidney.geo
SetFactory("OpenCASCADE");
Sphere(1) = {0, 0, 0, 1};
Dilate {{0, 0, 0}, {0.055, 0.030, 0.020}} { Volume{1}; }
Sphere(2) = {0, 0.043, 0, 0.022};
BooleanDifference(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };
Physical Volume("kidney", 1) = {3};
Physical Surface("capsule", 2) = Surface{:};
Mesh.MeshSizeMin = 0.004;
Mesh.MeshSizeMax = 0.006;
Mesh.MeshSizeFromCurvature = 12;
Mesh.Algorithm3D = 1;   // Delaunay
Mesh.Optimize = 1;
Mesh.RandomSeed = 1;
Mesh.Binary = 0;
