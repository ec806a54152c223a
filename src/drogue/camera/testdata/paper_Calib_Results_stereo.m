% Stereo calibration parameters after optimization, in the layout of the Camera Calibration
% Toolbox for MATLAB (J.-Y. Bouguet), Calib_Results_stereo.m.
%
% Built for drogue's tests from the figures printed in the paper (section 3.1, GT1920 pair):
% fc_left, fc_right, om, T and their uncertainties are the paper's. The paper gives neither
% the principal points nor the distortion: this fixture ASSUMES cc at the image center,
% ((nx-1)/2, (ny-1)/2) = (967.5, 727.5) for the 1936x1456 sensor, zero skew and kc = 0.
% The toolbox's pixel origin is the center of the upper-left pixel (as OpenCV's), so cc is
% K(0,2), K(1,2) unchanged.


%-- Intrinsic parameters of left camera:

%-- Focal length:
fc_left = [ 2788.27261 ; 2788.50299 ];

%-- Principal point:
cc_left = [ 967.5 ; 727.5 ];

%-- Skew coefficient:
alpha_c_left = 0.000000;

%-- Distortion coefficients:
kc_left = [ 0.000000 ; 0.000000 ; 0.000000 ; 0.000000 ; 0.000000 ];

%-- Focal length uncertainty:
fc_left_error = [ 1.30878 ; 1.31786 ];

%-- Principal point uncertainty:
cc_left_error = [ 0.000000 ; 0.000000 ];

%-- Skew coefficient uncertainty:
alpha_c_left_error = 0.000000;

%-- Distortion coefficients uncertainty:
kc_left_error = [ 0.000000 ; 0.000000 ; 0.000000 ; 0.000000 ; 0.000000 ];


%-- Intrinsic parameters of right camera:

%-- Focal length:
fc_right = [ 2806.12065 ; 2805.90578 ];

%-- Principal point:
cc_right = [ 967.5 ; 727.5 ];

%-- Skew coefficient:
alpha_c_right = 0.000000;

%-- Distortion coefficients:
kc_right = [ 0.000000 ; 0.000000 ; 0.000000 ; 0.000000 ; 0.000000 ];

%-- Focal length uncertainty:
fc_right_error = [ 1.34215 ; 1.36266 ];

%-- Principal point uncertainty:
cc_right_error = [ 0.000000 ; 0.000000 ];

%-- Skew coefficient uncertainty:
alpha_c_right_error = 0.000000;

%-- Distortion coefficients uncertainty:
kc_right_error = [ 0.000000 ; 0.000000 ; 0.000000 ; 0.000000 ; 0.000000 ];


%-- Extrinsic parameters (position of right camera wrt left camera):

%-- Rotation vector:
om = [ -0.00459 ; -0.00033 ; 0.00418 ];

%-- Translation vector:
T = [ -234.21569 ; 0.56396 ; 2.83945 ];

%-- Rotation vector uncertainty:
om_error = [ 0.00038 ; 0.00046 ; 0.00003 ];

%-- Translation vector uncertainty:
T_error = [ 0.05121 ; 0.04328 ; 0.32557 ];

%-- Image size:
nx = 1936;
ny = 1456;
