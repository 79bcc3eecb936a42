# pptrack track: every option (flags on the command line override this file)
out: out/track  # output directory
# poses:   # T_world_camera per frame (TUM: t tx ty tz qx qy qz qw); default: the frame's own pose, else a floor frame fixed at the first frame
# target:   # track id of the target (default: the first confirmed)
seed: 1  # particle filter seed
particles: 100  # particles per person
fps: 30  # stamps = index / fps for files without a grabber time
gamma: 0.9  # Eq. 20 weight of motion
alpha: 0.9  # Eq. 20 weight of colour
beta: 0.7  # Eq. 20 weight of HOG
gate: 9.21  # Mahalanobis gate (chi2, 2 dof)
body-sigma: 0.08  # sigma_b added to Eq. 7 [m]
body-offset: 0  # a body's centre lies this far beyond its visible side, along the ray [m]
confirm-hits: 3  # tentative -> confirmed after this many hits
confirm-window: 5  # ... within this many frames
lost-after: 0.5  # unseen (not occluded) this long: lost [s]
delete-after: 3  # others unseen this long: deleted [s]
forget-target-after: 120  # the target lost this long: deleted [s]
merge-distance: 0.35  # two live tracks this close with similar colour are one person [m]; 0: off
alert-after: 8  # target lost this long: search failed, alert [s]
map: false  # build the OctoMap and drive: also writes map.bt, map.png, commands.jsonl
no-drive: false  # with --map on sim: write the commands but keep the scripted robot path
follow-distance: 0.8  # kept from the target [m]
action-frames: 3  # alpha: frames that must agree before a turn / move changes
map-every: 5  # every n-th frame goes into the map
map-resolution: 0.05  # octree leaf [m]
max-range: 5  # rays beyond this mark nothing [m]
robot-radius: 0.25  # obstacle inflation [m]
robot-height: 1.2  # obstacles below this height [m]
unknown-free: false  # unknown cells are traversable
# svm:   # PCL linear SVM file (implies --classifier pcl)
# classifier:   # HOG classifier: auto | opencv | pcl | none
# ground:   # ground plane a,b,c,d in the camera frame (any sign); default: automatic
# intrinsics:   # fx,fy,cx,cy [px] (default 525,525,319.5,239.5)
voxel: 0.06  # voxel size [m]; also sets ground band, cluster tolerance
min-depth: 0  # range crop: nearest z kept [m]
max-depth: 5  # range crop: farthest z kept [m]
min-height: 1.3  # person height limit [m]
max-height: 2.3  # person height limit [m]
min-width: 0.1  # person width limit [m]
max-width: 8  # person width limit [m]
no-partial-views: false  # do not report people cut by the image's top edge (too near to be seen whole)
max-refit-deg: 5  # a per-frame ground refit may leave the first plane by this much [deg]
max-refit-shift: 0.1  # ... and change the camera's height by this much [m]
# min-confidence:   # HOG score a person must exceed (default: the classifier's Eq. 18 minimum, -1.5 PCL, -0.5 OpenCV)
