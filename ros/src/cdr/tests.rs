//! Whole-sample tests across the messages: the ROS layouts, padding and trailing bytes,
//! and the typed errors of malformed samples.

use super::*;

fn odometry_bytes() -> Vec<u8> {
    Odometry {
        header: Header::new(Time { sec: 1, nanosec: 2 }, "odom"),
        child_frame_id: "base_footprint".into(),
        ..Odometry::default()
    }
    .to_cdr()
}

#[test]
fn trailing_bytes_beyond_the_padding_are_rejected() {
    let good = odometry_bytes();
    assert!(Odometry::from_cdr(&good).is_ok());
    for pad in 1..=3 {
        let padded = [good.clone(), vec![0; pad]].concat();
        assert!(Odometry::from_cdr(&padded).is_ok(), "{pad} zero bytes of padding");
    }
    for tail in [vec![1], vec![0; 4], vec![0; 1 << 20]] {
        let n = tail.len();
        let long = [good.clone(), tail].concat();
        let e = Odometry::from_cdr(&long).unwrap_err();
        let expected = if long.len() > MAX_SAMPLE_BYTES {
            CdrError::TooLarge { len: long.len() }
        } else {
            CdrError::TrailingBytes { extra: n }
        };
        assert_eq!(e, expected);
    }
    // A TwistStamped read as a Twist (the bridge does not check types): 76 bytes, refused.
    let stamped = TwistStamped::default().to_cdr();
    assert!(Twist::from_cdr(&stamped).is_err());
}

#[test]
fn sizes_match_the_ros_layouts() {
    let stamp = Time { sec: 1, nanosec: 2 };
    assert_eq!(Twist::planar(0.1, 1.4).to_cdr().len(), 52);
    assert_eq!(Float64 { data: 1.0 }.to_cdr().len(), 12);
    assert_eq!(Float32 { data: 1.0 }.to_cdr().len(), 8);
    assert_eq!(Clock { clock: stamp }.to_cdr().len(), 12);
    let ts = TwistStamped {
        header: Header::new(stamp, "base_link"),
        twist: Twist::planar(0.1, 1.4),
    };
    assert_eq!(ts.to_cdr().len(), 76);
    let ps = PoseStamped {
        header: Header::new(stamp, "map"),
        pose: Pose::default(),
    };
    assert_eq!(ps.to_cdr().len(), 76);
    let odom = Odometry {
        header: Header::new(stamp, "odom"),
        child_frame_id: "base_footprint".into(),
        ..Odometry::default()
    };
    let bytes = odom.to_cdr();
    assert_eq!(bytes.len(), 724);
    assert_eq!(Odometry::from_cdr(&bytes).unwrap(), odom);
    assert_eq!(TwistStamped::from_cdr(&ts.to_cdr()).unwrap(), ts);
}

#[test]
fn malformed_samples_are_typed_errors() {
    assert_eq!(Twist::from_cdr(&[0, 1]), Err(CdrError::NoHeader { len: 2 }));
    assert_eq!(Twist::from_cdr(&[0, 0, 0, 0]), Err(CdrError::BigEndian(0, 0)));
    assert!(matches!(
        Twist::from_cdr(&[0, 1, 0, 0, 1, 2]),
        Err(CdrError::Truncated { field: "linear", .. })
    ));
    let mut bad = TwistStamped::default().to_cdr();
    bad[12] = 0xff; // the frame_id length
    assert!(matches!(
        TwistStamped::from_cdr(&bad),
        Err(CdrError::Truncated {
            field: "header.frame_id",
            ..
        })
    ));
    let mut zero = TwistStamped::default().to_cdr();
    zero[12] = 0;
    assert!(matches!(
        TwistStamped::from_cdr(&zero),
        Err(CdrError::EmptyStringLength { .. })
    ));
}
