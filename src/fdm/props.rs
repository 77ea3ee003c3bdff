//! The built-in property slots: JSBSim's own properties that the fixed kernels compute or read.
//!
//! Every per-instance value lives in a numbered slot. The first [`b::COUNT`] slots are the
//! built-ins listed here, at fixed indices the kernels use directly; an aircraft's own
//! properties, component states, constants and temporaries follow (see [`crate::fdm::ir`]).
//! Names are JSBSim's; names under `ftma/` are internal state that JSBSim does not expose.

/// Who may write a built-in slot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Access {
    /// Computed by a fixed kernel every frame; aircraft files may only read it.
    Computed,
    /// An input (pilot command, configuration): files, controls and the user may write it.
    Input,
}

macro_rules! builtins {
    ($( $id:ident = $name:literal, $default:expr, $access:ident; )*) => {
        #[allow(non_camel_case_types, clippy::upper_case_acronyms)]
        #[repr(u32)]
        enum Index { $($id,)* Count }
        /// Built-in slot indices, by name.
        pub mod b {
            $( #[doc = $name] pub const $id: u32 = super::Index::$id as u32; )*
            /// Number of built-in slots.
            pub const COUNT: u32 = super::Index::Count as u32;
        }
        /// JSBSim property name of each built-in slot, by index.
        pub const NAMES: &[&str] = &[$($name),*];
        /// Initial value of each built-in slot, by index.
        pub const DEFAULTS: &[f32] = &[$($default as f32),*];
        /// Access class of each built-in slot, by index.
        pub const ACCESS: &[Access] = &[$(Access::$access),*];
    };
}

builtins! {
    // --- simulation ---
    SIM_TIME = "simulation/sim-time-sec", 0.0, Computed;
    DT = "simulation/dt", 0.0, Computed;
    FRAME = "simulation/frame", 0.0, Computed;
    TERMINATE = "simulation/terminate", 0.0, Input;
    INSTANCE = "ftma/instance", 0.0, Computed;
    // --- equations-of-motion state (position relative to a per-instance reference point) ---
    LAT0 = "ftma/eom/lat0-rad", 0.0, Computed;
    LON0 = "ftma/eom/lon0-rad", 0.0, Computed;
    DLAT = "ftma/eom/dlat-rad", 0.0, Computed;
    DLON = "ftma/eom/dlon-rad", 0.0, Computed;
    H_SL_FT = "position/h-sl-ft", 0.0, Computed;
    VN = "velocities/v-north-fps", 0.0, Computed;
    VE = "velocities/v-east-fps", 0.0, Computed;
    VD = "velocities/v-down-fps", 0.0, Computed;
    Q0 = "ftma/eom/q0", 1.0, Computed;
    Q1 = "ftma/eom/q1", 0.0, Computed;
    Q2 = "ftma/eom/q2", 0.0, Computed;
    Q3 = "ftma/eom/q3", 0.0, Computed;
    PI = "velocities/pi-rad_sec", 0.0, Computed;
    QI = "velocities/qi-rad_sec", 0.0, Computed;
    RI = "velocities/ri-rad_sec", 0.0, Computed;
    // derivatives (computed at the end of a frame, integrated at the start of the next)
    VN_DOT = "ftma/eom/vn-dot", 0.0, Computed;
    VE_DOT = "ftma/eom/ve-dot", 0.0, Computed;
    VD_DOT = "ftma/eom/vd-dot", 0.0, Computed;
    VN_DOT1 = "ftma/eom/vn-dot-1", 0.0, Computed;
    VE_DOT1 = "ftma/eom/ve-dot-1", 0.0, Computed;
    VD_DOT1 = "ftma/eom/vd-dot-1", 0.0, Computed;
    LAT_DOT1 = "ftma/eom/lat-dot-1", 0.0, Computed;
    LON_DOT1 = "ftma/eom/lon-dot-1", 0.0, Computed;
    H_DOT1 = "ftma/eom/h-dot-1", 0.0, Computed;
    LAT_DOT2 = "ftma/eom/lat-dot-2", 0.0, Computed;
    LON_DOT2 = "ftma/eom/lon-dot-2", 0.0, Computed;
    H_DOT2 = "ftma/eom/h-dot-2", 0.0, Computed;
    PIDOT = "accelerations/pidot-rad_sec2", 0.0, Computed;
    QIDOT = "accelerations/qidot-rad_sec2", 0.0, Computed;
    RIDOT = "accelerations/ridot-rad_sec2", 0.0, Computed;
    PDOT = "accelerations/pdot-rad_sec2", 0.0, Computed;
    QDOT = "accelerations/qdot-rad_sec2", 0.0, Computed;
    RDOT = "accelerations/rdot-rad_sec2", 0.0, Computed;
    UDOT = "accelerations/udot-ft_sec2", 0.0, Computed;
    VDOT = "accelerations/vdot-ft_sec2", 0.0, Computed;
    WDOT = "accelerations/wdot-ft_sec2", 0.0, Computed;
    // body specific force (forces / mass) of the last Accelerations run
    BODY_AX = "ftma/eom/body-accel-x", 0.0, Computed;
    BODY_AY = "ftma/eom/body-accel-y", 0.0, Computed;
    BODY_AZ = "ftma/eom/body-accel-z", 0.0, Computed;
    GRAVITY = "accelerations/gravity-ft_sec2", 0.0, Computed;
    DIVERGED = "ftma/diverged", 0.0, Computed;
    // --- derived kinematics ---
    U = "velocities/u-fps", 0.0, Computed;
    V = "velocities/v-fps", 0.0, Computed;
    W = "velocities/w-fps", 0.0, Computed;
    U_AERO = "velocities/u-aero-fps", 0.0, Computed;
    V_AERO = "velocities/v-aero-fps", 0.0, Computed;
    W_AERO = "velocities/w-aero-fps", 0.0, Computed;
    P = "velocities/p-rad_sec", 0.0, Computed;
    Q = "velocities/q-rad_sec", 0.0, Computed;
    R = "velocities/r-rad_sec", 0.0, Computed;
    P_AERO = "velocities/p-aero-rad_sec", 0.0, Computed;
    Q_AERO = "velocities/q-aero-rad_sec", 0.0, Computed;
    R_AERO = "velocities/r-aero-rad_sec", 0.0, Computed;
    PHIDOT = "velocities/phidot-rad_sec", 0.0, Computed;
    THETADOT = "velocities/thetadot-rad_sec", 0.0, Computed;
    PSIDOT = "velocities/psidot-rad_sec", 0.0, Computed;
    PHI_RAD = "attitude/phi-rad", 0.0, Computed;
    THETA_RAD = "attitude/theta-rad", 0.0, Computed;
    PSI_RAD = "attitude/psi-rad", 0.0, Computed;
    PHI_DEG = "attitude/phi-deg", 0.0, Computed;
    THETA_DEG = "attitude/theta-deg", 0.0, Computed;
    PSI_DEG = "attitude/psi-deg", 0.0, Computed;
    ROLL_RAD = "attitude/roll-rad", 0.0, Computed;
    PITCH_RAD = "attitude/pitch-rad", 0.0, Computed;
    HEADING_RAD = "attitude/heading-true-rad", 0.0, Computed;
    H_DOT = "velocities/h-dot-fps", 0.0, Computed;
    H_SL_M = "position/h-sl-meters", 0.0, Computed;
    H_AGL_FT = "position/h-agl-ft", 0.0, Computed;
    H_AGL_KM = "position/h-agl-km", 0.0, Computed;
    GEOD_ALT_FT = "position/geod-alt-ft", 0.0, Computed;
    TERRAIN_FT = "position/terrain-elevation-asl-ft", 0.0, Input;
    LAT_GEOD_RAD = "position/lat-geod-rad", 0.0, Computed;
    LAT_GEOD_DEG = "position/lat-geod-deg", 0.0, Computed;
    LAT_GC_RAD = "position/lat-gc-rad", 0.0, Computed;
    LAT_GC_DEG = "position/lat-gc-deg", 0.0, Computed;
    LON_RAD = "position/long-gc-rad", 0.0, Computed;
    LON_DEG = "position/long-gc-deg", 0.0, Computed;
    // --- the visual reference point (FGAircraft's metrics, FGPropagate's VRP location) ---
    VRP_X_IN = "metrics/visualrefpoint-x-in", 0.0, Computed;
    VRP_Y_IN = "metrics/visualrefpoint-y-in", 0.0, Computed;
    VRP_Z_IN = "metrics/visualrefpoint-z-in", 0.0, Computed;
    VRP_LAT_GC_DEG = "position/vrp-gc-latitude_deg", 0.0, Computed;
    VRP_LON_DEG = "position/vrp-longitude_deg", 0.0, Computed;
    RADIUS_FT = "position/radius-to-vehicle-ft", 0.0, Computed;
    SEA_LEVEL_RADIUS = "inertial/sea-level-radius_ft", 0.0, Computed;
    VG = "velocities/vg-fps", 0.0, Computed;
    NED_VEL_MAG = "velocities/ned-velocity-mag-fps", 0.0, Computed;
    // FGPropagate's inertial velocity in ECI axes (src/fdm/eci.rs)
    ECI_VX = "velocities/eci-x-fps", 0.0, Computed;
    ECI_VY = "velocities/eci-y-fps", 0.0, Computed;
    ECI_VZ = "velocities/eci-z-fps", 0.0, Computed;
    ECI_VMAG = "velocities/eci-velocity-mag-fps", 0.0, Computed;
    // FGPropagate's orbital elements of the inertial state (src/fdm/orbit.rs), computed only
    // for a model that reads one of them (Model::orbital)
    ORB_H = "orbital/specific-angular-momentum-ft2_sec", 0.0, Computed;
    ORB_INCLINATION = "orbital/inclination-deg", 0.0, Computed;
    ORB_RAAN = "orbital/right-ascension-deg", 0.0, Computed;
    ORB_ECCENTRICITY = "orbital/eccentricity", 0.0, Computed;
    ORB_PERIGEE_ARG = "orbital/argument-of-perigee-deg", 0.0, Computed;
    ORB_TRUE_ANOMALY = "orbital/true-anomaly-deg", 0.0, Computed;
    ORB_APOAPSIS = "orbital/apoapsis-radius-ft", 0.0, Computed;
    ORB_PERIAPSIS = "orbital/periapsis-radius-ft", 0.0, Computed;
    ORB_PERIOD = "orbital/period-sec", 0.0, Computed;
    VT = "velocities/vt-fps", 0.0, Computed;
    VTRUE_FPS = "velocities/vtrue-fps", 0.0, Computed;
    VTRUE_KTS = "velocities/vtrue-kts", 0.0, Computed;
    MACH = "velocities/mach", 0.0, Computed;
    MACH_U = "velocities/machU", 0.0, Computed;
    VC_FPS = "velocities/vc-fps", 0.0, Computed;
    VC_KTS = "velocities/vc-kts", 0.0, Computed;
    VE_FPS = "velocities/ve-fps", 0.0, Computed;
    VE_KTS = "velocities/ve-kts", 0.0, Computed;
    GAMMA_RAD = "flight-path/gamma-rad", 0.0, Computed;
    GAMMA_DEG = "flight-path/gamma-deg", 0.0, Computed;
    PSI_GT_RAD = "flight-path/psi-gt-rad", 0.0, Computed;
    // --- atmosphere ---
    T_R = "atmosphere/T-R", 0.0, Computed;
    P_PSF = "atmosphere/P-psf", 0.0, Computed;
    RHO = "atmosphere/rho-slugs_ft3", 0.0, Computed;
    A_FPS = "atmosphere/a-fps", 0.0, Computed;
    T_SL = "atmosphere/T-sl-R", 0.0, Computed;
    RHO_SL = "atmosphere/rho-sl-slugs_ft3", 0.0, Computed;
    A_SL = "atmosphere/a-sl-fps", 0.0, Computed;
    P_SL = "atmosphere/P-sl-psf", 2116.228, Computed;
    THETA_ATM = "atmosphere/theta", 0.0, Computed;
    SIGMA = "atmosphere/sigma", 0.0, Computed;
    DELTA_ATM = "atmosphere/delta", 0.0, Computed;
    A_RATIO = "atmosphere/a-ratio", 0.0, Computed;
    DENSITY_ALT = "atmosphere/density-altitude", 0.0, Computed;
    PRESSURE_ALT = "atmosphere/pressure-altitude", 0.0, Computed;
    DELTA_T = "atmosphere/delta-T", 0.0, Input;
    // --- winds (FGWinds): the steady wind, a gust and turbulence, NED (ft/s, the air's
    // velocity: a wind from the north has a negative north component) ---
    WIND_N = "atmosphere/wind-north-fps", 0.0, Input;
    WIND_E = "atmosphere/wind-east-fps", 0.0, Input;
    WIND_D = "atmosphere/wind-down-fps", 0.0, Input;
    GUST_N = "atmosphere/gust-north-fps", 0.0, Input;
    GUST_E = "atmosphere/gust-east-fps", 0.0, Input;
    GUST_D = "atmosphere/gust-down-fps", 0.0, Input;
    TURB_N = "atmosphere/turb-north-fps", 0.0, Input;
    TURB_E = "atmosphere/turb-east-fps", 0.0, Input;
    TURB_D = "atmosphere/turb-down-fps", 0.0, Input;
    TOTAL_WIND_N = "atmosphere/total-wind-north-fps", 0.0, Computed;
    TOTAL_WIND_E = "atmosphere/total-wind-east-fps", 0.0, Computed;
    TOTAL_WIND_D = "atmosphere/total-wind-down-fps", 0.0, Computed;
    WIND_MAG = "atmosphere/wind-mag-fps", 0.0, Computed;
    PSIW = "atmosphere/psiw-rad", 0.0, Computed;
    P_TURB = "atmosphere/p-turb-rad_sec", 0.0, Computed;
    Q_TURB = "atmosphere/q-turb-rad_sec", 0.0, Computed;
    R_TURB = "atmosphere/r-turb-rad_sec", 0.0, Computed;
    TURB_TYPE = "atmosphere/turb-type", 3.0, Input;
    TURB_SEVERITY = "atmosphere/turbulence/milspec/severity", 0.0, Input;
    TURB_W20 = "atmosphere/turbulence/milspec/windspeed_at_20ft_AGL-fps", 0.0, Input;
    XI_U = "ftma/winds/xi-u-fps", 0.0, Computed;
    XI_V = "ftma/winds/xi-v-fps", 0.0, Computed;
    XI_W = "ftma/winds/xi-w-fps", 0.0, Computed;
    XI_P = "ftma/winds/xi-p-rad_sec", 0.0, Computed;
    XI_Q = "ftma/winds/xi-q-rad_sec", 0.0, Computed;
    XI_R = "ftma/winds/xi-r-rad_sec", 0.0, Computed;
    // FGWinds' 1 - cosine gust (src/fdm/cosine_gust.rs): its profile (s), magnitude (ft/s),
    // frame (1 body, 2 wind, 3 local NED) and direction, and `start` (the gust runs while it
    // is non-zero; it falls back to 0 when the gust ends); then its state and NED velocity
    COSGUST_STARTUP = "atmosphere/cosine-gust/startup-duration-sec", 2.0, Input;
    COSGUST_STEADY = "atmosphere/cosine-gust/steady-duration-sec", 4.0, Input;
    COSGUST_END = "atmosphere/cosine-gust/end-duration-sec", 2.0, Input;
    COSGUST_MAG = "atmosphere/cosine-gust/magnitude-ft_sec", 1.0, Input;
    COSGUST_FRAME = "atmosphere/cosine-gust/frame", 3.0, Input;
    COSGUST_X = "atmosphere/cosine-gust/X-velocity-ft_sec", 0.0, Input;
    COSGUST_Y = "atmosphere/cosine-gust/Y-velocity-ft_sec", 0.0, Input;
    COSGUST_Z = "atmosphere/cosine-gust/Z-velocity-ft_sec", 0.0, Input;
    COSGUST_START = "atmosphere/cosine-gust/start", 0.0, Input;
    COSGUST_ELAPSED = "ftma/winds/cosine-gust-elapsed-sec", 0.0, Computed;
    COSGUST_DIR_N = "ftma/winds/cosine-gust-dir-north", 0.0, Computed;
    COSGUST_DIR_E = "ftma/winds/cosine-gust-dir-east", 0.0, Computed;
    COSGUST_DIR_D = "ftma/winds/cosine-gust-dir-down", 0.0, Computed;
    COSGUST_N = "ftma/winds/cosine-gust-north-fps", 0.0, Computed;
    COSGUST_E = "ftma/winds/cosine-gust-east-fps", 0.0, Computed;
    COSGUST_D = "ftma/winds/cosine-gust-down-fps", 0.0, Computed;
    KIN_VISC = "atmosphere/kinematic-viscosity-ft2_s", 0.0, Computed;
    TAT_R = "propulsion/tat-r", 0.0, Computed;
    TAT_C = "propulsion/tat-c", 0.0, Computed;
    PT_PSF = "propulsion/pt-lbs_sqft", 0.0, Computed;
    // --- aerodynamic auxiliaries ---
    ALPHA_RAD = "aero/alpha-rad", 0.0, Computed;
    ALPHA_DEG = "aero/alpha-deg", 0.0, Computed;
    BETA_RAD = "aero/beta-rad", 0.0, Computed;
    BETA_DEG = "aero/beta-deg", 0.0, Computed;
    MAG_BETA_RAD = "aero/mag-beta-rad", 0.0, Computed;
    MAG_BETA_DEG = "aero/mag-beta-deg", 0.0, Computed;
    ALPHADOT_RAD = "aero/alphadot-rad_sec", 0.0, Computed;
    ALPHADOT_DEG = "aero/alphadot-deg_sec", 0.0, Computed;
    BETADOT_RAD = "aero/betadot-rad_sec", 0.0, Computed;
    BETADOT_DEG = "aero/betadot-deg_sec", 0.0, Computed;
    QBAR = "aero/qbar-psf", 0.0, Computed;
    QBAR_UW = "aero/qbarUW-psf", 0.0, Computed;
    QBAR_UV = "aero/qbarUV-psf", 0.0, Computed;
    QBAR_AREA = "aero/qbar-area", 0.0, Computed;
    BI2VEL = "aero/bi2vel", 0.0, Computed;
    CI2VEL = "aero/ci2vel", 0.0, Computed;
    ALPHA_WING = "aero/alpha-wing-rad", 0.0, Computed;
    H_B_CG = "aero/h_b-cg-ft", 0.0, Computed;
    H_B_MAC = "aero/h_b-mac-ft", 0.0, Computed;
    CL_SQUARED = "aero/cl-squared", 0.0, Computed;
    STALL_HYST = "aero/stall-hyst-norm", 0.0, Computed;
    REYNOLDS = "aero/Re", 0.0, Computed;
    LOD = "forces/lod-norm", 0.0, Computed;
    // --- accelerations seen by the pilot ---
    A_PILOT_X = "accelerations/a-pilot-x-ft_sec2", 0.0, Computed;
    A_PILOT_Y = "accelerations/a-pilot-y-ft_sec2", 0.0, Computed;
    A_PILOT_Z = "accelerations/a-pilot-z-ft_sec2", 0.0, Computed;
    N_PILOT_X = "accelerations/n-pilot-x-norm", 0.0, Computed;
    N_PILOT_Y = "accelerations/n-pilot-y-norm", 0.0, Computed;
    N_PILOT_Z = "accelerations/n-pilot-z-norm", 0.0, Computed;
    NX = "accelerations/Nx", 0.0, Computed;
    NY = "accelerations/Ny", 0.0, Computed;
    NZ = "accelerations/Nz", 0.0, Computed;
    LOAD_FACTOR = "forces/load-factor", 0.0, Computed;
    // --- forces and moments (body axes, lbf and lbf*ft) ---
    FBX_AERO = "forces/fbx-aero-lbs", 0.0, Computed;
    FBY_AERO = "forces/fby-aero-lbs", 0.0, Computed;
    FBZ_AERO = "forces/fbz-aero-lbs", 0.0, Computed;
    FWX_AERO = "forces/fwx-aero-lbs", 0.0, Computed;
    FWY_AERO = "forces/fwy-aero-lbs", 0.0, Computed;
    FWZ_AERO = "forces/fwz-aero-lbs", 0.0, Computed;
    FBX_PROP = "forces/fbx-prop-lbs", 0.0, Computed;
    FBY_PROP = "forces/fby-prop-lbs", 0.0, Computed;
    FBZ_PROP = "forces/fbz-prop-lbs", 0.0, Computed;
    FBX_EXT = "forces/fbx-external-lbs", 0.0, Computed;
    FBY_EXT = "forces/fby-external-lbs", 0.0, Computed;
    FBZ_EXT = "forces/fbz-external-lbs", 0.0, Computed;
    FBX_GEAR = "forces/fbx-gear-lbs", 0.0, Computed;
    FBY_GEAR = "forces/fby-gear-lbs", 0.0, Computed;
    FBZ_GEAR = "forces/fbz-gear-lbs", 0.0, Computed;
    FBX_BUOY = "forces/fbx-buoyancy-lbs", 0.0, Computed;
    FBY_BUOY = "forces/fby-buoyancy-lbs", 0.0, Computed;
    FBZ_BUOY = "forces/fbz-buoyancy-lbs", 0.0, Computed;
    FBX_TOTAL = "forces/fbx-total-lbs", 0.0, Computed;
    FBY_TOTAL = "forces/fby-total-lbs", 0.0, Computed;
    FBZ_TOTAL = "forces/fbz-total-lbs", 0.0, Computed;
    L_AERO = "moments/l-aero-lbsft", 0.0, Computed;
    M_AERO = "moments/m-aero-lbsft", 0.0, Computed;
    N_AERO = "moments/n-aero-lbsft", 0.0, Computed;
    L_PROP = "moments/l-prop-lbsft", 0.0, Computed;
    M_PROP = "moments/m-prop-lbsft", 0.0, Computed;
    N_PROP = "moments/n-prop-lbsft", 0.0, Computed;
    L_EXT = "moments/l-external-lbsft", 0.0, Computed;
    M_EXT = "moments/m-external-lbsft", 0.0, Computed;
    N_EXT = "moments/n-external-lbsft", 0.0, Computed;
    L_GEAR = "moments/l-gear-lbsft", 0.0, Computed;
    M_GEAR = "moments/m-gear-lbsft", 0.0, Computed;
    N_GEAR = "moments/n-gear-lbsft", 0.0, Computed;
    L_BUOY = "moments/l-buoyancy-lbsft", 0.0, Computed;
    M_BUOY = "moments/m-buoyancy-lbsft", 0.0, Computed;
    N_BUOY = "moments/n-buoyancy-lbsft", 0.0, Computed;
    L_TOTAL = "moments/l-total-lbsft", 0.0, Computed;
    M_TOTAL = "moments/m-total-lbsft", 0.0, Computed;
    N_TOTAL = "moments/n-total-lbsft", 0.0, Computed;
    // --- mass properties ---
    MASS = "inertia/mass-slugs", 0.0, Computed;
    WEIGHT = "inertia/weight-lbs", 0.0, Computed;
    EMPTY_WEIGHT = "inertia/empty-weight-lbs", 0.0, Computed;
    CG_X = "inertia/cg-x-in", 0.0, Computed;
    CG_Y = "inertia/cg-y-in", 0.0, Computed;
    CG_Z = "inertia/cg-z-in", 0.0, Computed;
    IXX = "inertia/ixx-slugs_ft2", 0.0, Computed;
    IYY = "inertia/iyy-slugs_ft2", 0.0, Computed;
    IZZ = "inertia/izz-slugs_ft2", 0.0, Computed;
    IXY = "inertia/ixy-slugs_ft2", 0.0, Computed;
    IXZ = "inertia/ixz-slugs_ft2", 0.0, Computed;
    IYZ = "inertia/iyz-slugs_ft2", 0.0, Computed;
    // inverse of the inertia matrix (symmetric)
    JINV_XX = "ftma/mass/jinv-xx", 0.0, Computed;
    JINV_YY = "ftma/mass/jinv-yy", 0.0, Computed;
    JINV_ZZ = "ftma/mass/jinv-zz", 0.0, Computed;
    JINV_XY = "ftma/mass/jinv-xy", 0.0, Computed;
    JINV_XZ = "ftma/mass/jinv-xz", 0.0, Computed;
    JINV_YZ = "ftma/mass/jinv-yz", 0.0, Computed;
    TOTAL_FUEL = "propulsion/total-fuel-lbs", 0.0, Computed;
    // --- metrics (set from the file at load) ---
    SW = "metrics/Sw-sqft", 0.0, Computed;
    BW = "metrics/bw-ft", 0.0, Computed;
    CBARW = "metrics/cbarw-ft", 0.0, Computed;
    IW_RAD = "metrics/iw-rad", 0.0, Computed;
    IW_DEG = "metrics/iw-deg", 0.0, Computed;
    SH = "metrics/Sh-sqft", 0.0, Computed;
    LH = "metrics/lh-ft", 0.0, Computed;
    SV = "metrics/Sv-sqft", 0.0, Computed;
    LV = "metrics/lv-ft", 0.0, Computed;
    LH_NORM = "metrics/lh-norm", 0.0, Computed;
    LV_NORM = "metrics/lv-norm", 0.0, Computed;
    VBARH = "metrics/vbarh-norm", 0.0, Computed;
    VBARV = "metrics/vbarv-norm", 0.0, Computed;
    ARP_X = "metrics/aero-rp-x-in", 0.0, Input;
    ARP_Y = "metrics/aero-rp-y-in", 0.0, Input;
    ARP_Z = "metrics/aero-rp-z-in", 0.0, Input;
    EYE_X = "metrics/eyepoint-x-in", 0.0, Computed;
    EYE_Y = "metrics/eyepoint-y-in", 0.0, Computed;
    EYE_Z = "metrics/eyepoint-z-in", 0.0, Computed;
    // --- flight controls: pilot commands ---
    AILERON_CMD = "fcs/aileron-cmd-norm", 0.0, Input;
    ELEVATOR_CMD = "fcs/elevator-cmd-norm", 0.0, Input;
    RUDDER_CMD = "fcs/rudder-cmd-norm", 0.0, Input;
    FLAP_CMD = "fcs/flap-cmd-norm", 0.0, Input;
    SPEEDBRAKE_CMD = "fcs/speedbrake-cmd-norm", 0.0, Input;
    SPOILER_CMD = "fcs/spoiler-cmd-norm", 0.0, Input;
    PITCH_TRIM_CMD = "fcs/pitch-trim-cmd-norm", 0.0, Input;
    ROLL_TRIM_CMD = "fcs/roll-trim-cmd-norm", 0.0, Input;
    YAW_TRIM_CMD = "fcs/yaw-trim-cmd-norm", 0.0, Input;
    STEER_CMD = "fcs/steer-cmd-norm", 0.0, Input;
    CENTER_BRAKE = "fcs/center-brake-cmd-norm", 0.0, Input;
    LEFT_BRAKE = "fcs/left-brake-cmd-norm", 0.0, Input;
    RIGHT_BRAKE = "fcs/right-brake-cmd-norm", 0.0, Input;
    GEAR_CMD = "gear/gear-cmd-norm", 1.0, Input;
    GEAR_POS = "gear/gear-pos-norm", 1.0, Input;
    GEAR_WOW = "gear/wow", 0.0, Computed;
    TAILHOOK_POS = "gear/tailhook-pos-norm", 0.0, Input;
    // --- flight controls: surface positions (rad and deg linked, norm separate) ---
    LEFT_AILERON_POS_RAD = "fcs/left-aileron-pos-rad", 0.0, Input;
    LEFT_AILERON_POS_DEG = "fcs/left-aileron-pos-deg", 0.0, Input;
    LEFT_AILERON_POS_NORM = "fcs/left-aileron-pos-norm", 0.0, Input;
    MAG_LEFT_AILERON_POS_RAD = "fcs/mag-left-aileron-pos-rad", 0.0, Computed;
    RIGHT_AILERON_POS_RAD = "fcs/right-aileron-pos-rad", 0.0, Input;
    RIGHT_AILERON_POS_DEG = "fcs/right-aileron-pos-deg", 0.0, Input;
    RIGHT_AILERON_POS_NORM = "fcs/right-aileron-pos-norm", 0.0, Input;
    MAG_RIGHT_AILERON_POS_RAD = "fcs/mag-right-aileron-pos-rad", 0.0, Computed;
    ELEVATOR_POS_RAD = "fcs/elevator-pos-rad", 0.0, Input;
    ELEVATOR_POS_DEG = "fcs/elevator-pos-deg", 0.0, Input;
    ELEVATOR_POS_NORM = "fcs/elevator-pos-norm", 0.0, Input;
    MAG_ELEVATOR_POS_RAD = "fcs/mag-elevator-pos-rad", 0.0, Computed;
    RUDDER_POS_RAD = "fcs/rudder-pos-rad", 0.0, Input;
    RUDDER_POS_DEG = "fcs/rudder-pos-deg", 0.0, Input;
    RUDDER_POS_NORM = "fcs/rudder-pos-norm", 0.0, Input;
    MAG_RUDDER_POS_RAD = "fcs/mag-rudder-pos-rad", 0.0, Computed;
    FLAP_POS_RAD = "fcs/flap-pos-rad", 0.0, Input;
    FLAP_POS_DEG = "fcs/flap-pos-deg", 0.0, Input;
    FLAP_POS_NORM = "fcs/flap-pos-norm", 0.0, Input;
    SPEEDBRAKE_POS_RAD = "fcs/speedbrake-pos-rad", 0.0, Input;
    SPEEDBRAKE_POS_DEG = "fcs/speedbrake-pos-deg", 0.0, Input;
    SPEEDBRAKE_POS_NORM = "fcs/speedbrake-pos-norm", 0.0, Input;
    MAG_SPEEDBRAKE_POS_RAD = "fcs/mag-speedbrake-pos-rad", 0.0, Computed;
    SPOILER_POS_RAD = "fcs/spoiler-pos-rad", 0.0, Input;
    SPOILER_POS_DEG = "fcs/spoiler-pos-deg", 0.0, Input;
    SPOILER_POS_NORM = "fcs/spoiler-pos-norm", 0.0, Input;
    MAG_SPOILER_POS_RAD = "fcs/mag-spoiler-pos-rad", 0.0, Computed;
    // --- trim bookkeeping ---
    TRIM_COMPLETED = "simulation/trim-completed", 0.0, Computed;
    // --- the maneuvering task's targets of each instance (not JSBSim's; set from the start) ---
    TARGET_H = "ftma/task/target-altitude-ft", 0.0, Input;
    TARGET_M = "ftma/task/target-mach", 0.0, Input;
}

/// Surface-position triples JSBSim keeps linked: writing the radian (or degree) property
/// updates the other and the magnitude property; the normalised one is separate.
pub const LINKED_SURFACES: &[(u32, u32, Option<u32>)] = &[
    (b::LEFT_AILERON_POS_RAD, b::LEFT_AILERON_POS_DEG, Some(b::MAG_LEFT_AILERON_POS_RAD)),
    (b::RIGHT_AILERON_POS_RAD, b::RIGHT_AILERON_POS_DEG, Some(b::MAG_RIGHT_AILERON_POS_RAD)),
    (b::ELEVATOR_POS_RAD, b::ELEVATOR_POS_DEG, Some(b::MAG_ELEVATOR_POS_RAD)),
    (b::RUDDER_POS_RAD, b::RUDDER_POS_DEG, Some(b::MAG_RUDDER_POS_RAD)),
    (b::FLAP_POS_RAD, b::FLAP_POS_DEG, None),
    (b::SPEEDBRAKE_POS_RAD, b::SPEEDBRAKE_POS_DEG, Some(b::MAG_SPEEDBRAKE_POS_RAD)),
    (b::SPOILER_POS_RAD, b::SPOILER_POS_DEG, Some(b::MAG_SPOILER_POS_RAD)),
];

/// Canonical form of a JSBSim property name: leading '/' removed and every `[0]` index
/// dropped (`propulsion/engine[0]/thrust-lbs` is `propulsion/engine/thrust-lbs`).
pub fn canonical(name: &str) -> String {
    let trimmed = name.trim().trim_start_matches('/');
    trimmed.replace("[0]", "")
}

/// Index of a built-in property, by (canonical) name.
pub fn builtin(name: &str) -> Option<u32> {
    let c = canonical(name);
    NAMES.iter().position(|n| *n == c).map(|i| i as u32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_tables_agree() {
        assert_eq!(NAMES.len(), b::COUNT as usize);
        assert_eq!(DEFAULTS.len(), NAMES.len());
        let mut sorted: Vec<_> = NAMES.to_vec();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), NAMES.len());
    }

    #[test]
    fn canonical_drops_index_zero() {
        assert_eq!(canonical("/propulsion/engine[0]/thrust-lbs"), "propulsion/engine/thrust-lbs");
        assert_eq!(builtin("aero/alpha-rad"), Some(b::ALPHA_RAD));
        assert_eq!(canonical("fcs/throttle-cmd-norm[1]"), "fcs/throttle-cmd-norm[1]");
    }
}
