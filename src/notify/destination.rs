//! Safe destinations: a webhook goes to `https` (or `http` to a host the operator allows),
//! and never, unless the operator allows it, to an address of this machine, its private
//! networks or a cloud's metadata service — whatever name the URL gives it. The check runs at
//! submission and again before every attempt (a name's addresses may change), and an attempt
//! connects to the addresses checked, not to a second resolution of the name.
//!
//! Resolution is behind [`Resolver`], so that tests check the refusals with a stub and never
//! connect to those ranges.

use std::fmt;
use std::io;
use std::net::{IpAddr, Ipv4Addr, Ipv6Addr, SocketAddr};
use std::str::FromStr;
use std::sync::Arc;
use std::time::Duration;

use futures::future::BoxFuture;
use reqwest::Url;

/// A name that does not resolve within this is refused (at submission) or retried.
const RESOLVE_TIMEOUT: Duration = Duration::from_secs(5);
/// Longest URL accepted.
pub const MAX_URL_LEN: usize = 2048;

/// Resolves a host name to its addresses.
pub trait Resolver: Send + Sync {
    fn resolve<'a>(&'a self, host: &'a str, port: u16) -> BoxFuture<'a, io::Result<Vec<IpAddr>>>;
}

/// The operating system's resolver.
#[derive(Clone, Copy, Debug, Default)]
pub struct SystemResolver;

impl Resolver for SystemResolver {
    fn resolve<'a>(&'a self, host: &'a str, port: u16) -> BoxFuture<'a, io::Result<Vec<IpAddr>>> {
        Box::pin(async move {
            let addrs = tokio::net::lookup_host((host, port)).await?;
            Ok(addrs.map(|a| a.ip()).collect())
        })
    }
}

/// One entry of `--webhook-allow`: a host name, an address, or a network (`10.0.0.0/8`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Allowed {
    Host(String),
    Net { addr: IpAddr, prefix: u8 },
}

impl FromStr for Allowed {
    type Err = String;

    fn from_str(s: &str) -> Result<Allowed, String> {
        let s = s.trim();
        let (addr, prefix) = match s.split_once('/') {
            Some((addr, prefix)) => (addr, Some(prefix)),
            None => (s, None),
        };
        let addr = addr.trim_start_matches('[').trim_end_matches(']');
        match (IpAddr::from_str(addr), prefix) {
            (Ok(ip), prefix) => {
                let max = if ip.is_ipv4() { 32 } else { 128 };
                let prefix = match prefix {
                    None => max,
                    Some(p) => p
                        .parse::<u8>()
                        .ok()
                        .filter(|p| *p <= max)
                        .ok_or_else(|| format!("{s}: the prefix length must be 0 to {max}"))?,
                };
                Ok(Allowed::Net { addr: ip, prefix })
            }
            (Err(_), Some(_)) => Err(format!("{s}: a network is an address and a prefix")),
            (Err(_), None) if valid_host(s) => Ok(Allowed::Host(s.to_ascii_lowercase())),
            (Err(_), None) => Err(format!(
                "{s}: neither a host name, an address nor a network"
            )),
        }
    }
}

fn valid_host(s: &str) -> bool {
    !s.is_empty()
        && s.len() <= 253
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '.')
}

impl Allowed {
    fn contains(&self, ip: IpAddr) -> bool {
        let Allowed::Net { addr, prefix } = self else {
            return false;
        };
        match (addr, canonical(ip)) {
            (IpAddr::V4(net), IpAddr::V4(ip)) => {
                let mask = u32::MAX.checked_shl(32 - u32::from(*prefix)).unwrap_or(0);
                u32::from(*net) & mask == u32::from(ip) & mask
            }
            (IpAddr::V6(net), IpAddr::V6(ip)) => {
                let mask = u128::MAX.checked_shl(128 - u32::from(*prefix)).unwrap_or(0);
                u128::from(*net) & mask == u128::from(ip) & mask
            }
            _ => false,
        }
    }
}

/// An IPv4 address written as IPv6 (`::ffff:10.0.0.1`) is the IPv4 address.
fn canonical(ip: IpAddr) -> IpAddr {
    match ip {
        IpAddr::V6(v6) => v6.to_ipv4_mapped().map_or(IpAddr::V6(v6), IpAddr::V4),
        v4 => v4,
    }
}

/// Why an address is no destination unless allowed, or `None` for a public address.
pub fn forbidden(ip: IpAddr) -> Option<&'static str> {
    match canonical(ip) {
        IpAddr::V4(v4) => forbidden_v4(v4),
        IpAddr::V6(v6) => forbidden_v6(v6),
    }
}

fn forbidden_v4(ip: Ipv4Addr) -> Option<&'static str> {
    let [a, b, ..] = ip.octets();
    Some(match () {
        _ if ip == Ipv4Addr::new(169, 254, 169, 254) => "cloud metadata",
        _ if ip.is_unspecified() || a == 0 => "unspecified",
        _ if ip.is_loopback() => "loopback",
        _ if ip.is_link_local() => "link-local",
        _ if ip.is_private() => "private",
        _ if a == 100 && (64..128).contains(&b) => "shared (CGNAT)",
        _ if ip.is_broadcast() => "broadcast",
        _ if ip.is_multicast() => "multicast",
        // 240.0.0.0/4, reserved.
        _ if a >= 240 => "reserved",
        _ => return None,
    })
}

fn forbidden_v6(ip: Ipv6Addr) -> Option<&'static str> {
    let first = ip.segments()[0];
    Some(match () {
        _ if ip == Ipv6Addr::new(0xfd00, 0xec2, 0, 0, 0, 0, 0, 0x254) => "cloud metadata",
        _ if ip.is_unspecified() => "unspecified",
        _ if ip.is_loopback() => "loopback",
        _ if first & 0xffc0 == 0xfe80 => "link-local",
        _ if first & 0xfe00 == 0xfc00 => "private (unique local)",
        _ if ip.is_multicast() => "multicast",
        _ => return None,
    })
}

/// The form of a destination, without resolving it (what `metrodyn keys create` can check:
/// it has no allow-list, so the node that uses the URL checks the rest): an absolute
/// `https` or `http` URL, at most [`MAX_URL_LEN`] long, with a host and a port and no
/// credentials. The reason names what is wrong.
pub fn check_form(url: &str) -> Result<(Url, u16), String> {
    if url.len() > MAX_URL_LEN {
        return Err(format!("longer than {MAX_URL_LEN} characters"));
    }
    let parsed = Url::parse(url).map_err(|e| format!("not an absolute URL ({e})"))?;
    if !matches!(parsed.scheme(), "https" | "http") {
        return Err("the scheme must be https (or http to a host the operator allows)".into());
    }
    if !parsed.username().is_empty() || parsed.password().is_some() {
        return Err("credentials in the URL are refused: the signature authenticates".into());
    }
    let Some(port) = parsed.port_or_known_default() else {
        return Err("no port".into());
    };
    if parsed.host().is_none() {
        return Err("no host".into());
    }
    Ok((parsed, port))
}

/// Why a destination is refused.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Refusal {
    /// Never acceptable as it stands (a scheme, a forbidden address): not retried.
    Refused(String),
    /// The name did not resolve (now): retried at delivery, refused at submission.
    Unresolved(String),
}

impl Refusal {
    pub fn reason(&self) -> &str {
        match self {
            Refusal::Refused(r) | Refusal::Unresolved(r) => r,
        }
    }
}

/// A destination checked: where to connect.
#[derive(Clone, Debug)]
pub struct Checked {
    pub url: Url,
    /// The URL's host name (`None` for an address), and the addresses checked for it.
    pub name: Option<String>,
    pub addrs: Vec<SocketAddr>,
}

/// The operator's allow-list and the resolver: what decides where webhooks may go.
#[derive(Clone)]
pub struct Destinations {
    allowed: Vec<Allowed>,
    resolver: Arc<dyn Resolver>,
}

impl fmt::Debug for Destinations {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Destinations")
            .field("allowed", &self.allowed)
            .finish_non_exhaustive()
    }
}

impl Default for Destinations {
    fn default() -> Self {
        Destinations::new(Vec::new(), Arc::new(SystemResolver))
    }
}

impl Destinations {
    pub fn new(allowed: Vec<Allowed>, resolver: Arc<dyn Resolver>) -> Destinations {
        Destinations { allowed, resolver }
    }

    /// Check `url`: its form, its scheme, and every address its host resolves to.
    pub async fn check(&self, url: &str) -> Result<Checked, Refusal> {
        let refused = |r: String| Err(Refusal::Refused(r));
        let (parsed, port) = check_form(url).map_err(Refusal::Refused)?;
        let (name, ips) = match parsed.host() {
            Some(url::Host::Domain(name)) => {
                let name = name.to_ascii_lowercase();
                let ips = self.resolve(&name, port).await?;
                (Some(name), ips)
            }
            Some(url::Host::Ipv4(ip)) => (None, vec![IpAddr::V4(ip)]),
            Some(url::Host::Ipv6(ip)) => (None, vec![IpAddr::V6(ip)]),
            None => return refused("no host".into()),
        };
        let host_allowed = self.host_allowed(&parsed);
        for ip in &ips {
            let allowed = host_allowed || self.allowed.iter().any(|a| a.contains(*ip));
            if let (false, Some(kind)) = (allowed, forbidden(*ip)) {
                return refused(format!(
                    "the host is {ip}, a {kind} address, which the operator does not allow \
                     (--webhook-allow)"
                ));
            }
        }
        let all_allowed = ips
            .iter()
            .all(|ip| self.allowed.iter().any(|a| a.contains(*ip)));
        if parsed.scheme() == "http" && !(host_allowed || all_allowed) {
            return refused(
                "http goes only to hosts the operator allows (--webhook-allow); \
                            use https"
                    .into(),
            );
        }
        let addrs = ips
            .into_iter()
            .map(|ip| SocketAddr::new(ip, port))
            .collect();
        Ok(Checked {
            url: parsed,
            name,
            addrs,
        })
    }

    fn host_allowed(&self, url: &Url) -> bool {
        let host = url.host_str().unwrap_or("").to_ascii_lowercase();
        self.allowed
            .iter()
            .any(|a| matches!(a, Allowed::Host(h) if *h == host))
    }

    async fn resolve(&self, name: &str, port: u16) -> Result<Vec<IpAddr>, Refusal> {
        let unresolved =
            |why: String| Refusal::Unresolved(format!("{name} does not resolve: {why}"));
        match tokio::time::timeout(RESOLVE_TIMEOUT, self.resolver.resolve(name, port)).await {
            Err(_) => Err(unresolved("no answer in time".into())),
            Ok(Err(e)) => Err(unresolved(e.to_string())),
            Ok(Ok(ips)) if ips.is_empty() => Err(unresolved("no address".into())),
            Ok(Ok(ips)) => Ok(ips),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_form_alone_is_checked_without_resolving() {
        // A loopback or private host passes the form: the allow-list decides, later.
        for ok in ["https://hooks.example.com/m", "http://10.0.0.1:9000/h"] {
            assert!(check_form(ok).is_ok(), "{ok}");
        }
        for bad in [
            "ftp://a.test/",
            "not a url",
            "https://u:p@a.test/",
            "data:text/plain,x",
        ] {
            assert!(check_form(bad).is_err(), "{bad}");
        }
        assert!(check_form(&format!("https://{}/", "a".repeat(MAX_URL_LEN))).is_err());
    }

    /// Names resolve to what the test says, and nothing is ever connected to.
    struct Stub(Vec<(&'static str, IpAddr)>);

    impl Resolver for Stub {
        fn resolve<'a>(&'a self, host: &'a str, _: u16) -> BoxFuture<'a, io::Result<Vec<IpAddr>>> {
            let ips: Vec<IpAddr> = self
                .0
                .iter()
                .filter(|(h, _)| *h == host)
                .map(|(_, ip)| *ip)
                .collect();
            Box::pin(async move { Ok(ips) })
        }
    }

    fn destinations(allow: &[&str]) -> Destinations {
        let stub = Stub(vec![
            ("public.test", "93.184.216.34".parse().unwrap()),
            ("metadata.test", "169.254.169.254".parse().unwrap()),
            ("metadata6.test", "fd00:ec2::254".parse().unwrap()),
            ("intranet.test", "10.1.2.3".parse().unwrap()),
            ("router.test", "192.168.0.1".parse().unwrap()),
            ("lan.test", "172.20.0.5".parse().unwrap()),
            ("cgnat.test", "100.64.0.9".parse().unwrap()),
            ("link.test", "169.254.10.10".parse().unwrap()),
            ("link6.test", "fe80::1".parse().unwrap()),
            ("ula.test", "fc00::7".parse().unwrap()),
            ("mapped.test", "::ffff:127.0.0.1".parse().unwrap()),
            // A name with one public and one private address is refused: the connection
            // could go to either.
            ("mixed.test", "93.184.216.34".parse().unwrap()),
            ("mixed.test", "10.0.0.1".parse().unwrap()),
        ]);
        let allow = allow.iter().map(|a| a.parse().unwrap()).collect();
        Destinations::new(allow, Arc::new(stub))
    }

    fn refusal(d: &Destinations, url: &str) -> String {
        let rt = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .unwrap();
        match rt.block_on(d.check(url)) {
            Ok(checked) => panic!("{url} accepted: {checked:?}"),
            Err(r) => r.reason().to_string(),
        }
    }

    fn accepted(d: &Destinations, url: &str) -> Vec<SocketAddr> {
        let rt = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .unwrap();
        rt.block_on(d.check(url))
            .unwrap_or_else(|r| panic!("{url}: {r:?}"))
            .addrs
    }

    #[test]
    fn private_link_local_and_metadata_ranges_are_refused_by_name_and_address() {
        let d = destinations(&[]);
        for (url, kind) in [
            ("https://metadata.test/", "cloud metadata"),
            ("https://169.254.169.254/latest", "cloud metadata"),
            ("https://metadata6.test/", "cloud metadata"),
            ("https://intranet.test/", "private"),
            ("https://router.test/", "private"),
            ("https://lan.test/", "private"),
            ("https://cgnat.test/", "CGNAT"),
            ("https://link.test/", "link-local"),
            ("https://link6.test/", "link-local"),
            ("https://ula.test/", "unique local"),
            ("https://mapped.test/", "loopback"),
            ("https://mixed.test/", "private"),
            ("https://127.0.0.1/", "loopback"),
            ("https://[::1]/", "loopback"),
            ("https://0.0.0.0/", "unspecified"),
            ("https://[::]/", "unspecified"),
            ("https://224.0.0.1/", "multicast"),
            ("https://255.255.255.255/", "broadcast"),
        ] {
            let reason = refusal(&d, url);
            assert!(reason.contains(kind), "{url}: {reason}");
        }
        assert_eq!(accepted(&d, "https://public.test/hook").len(), 1);
    }

    #[test]
    fn http_needs_the_operator_and_other_schemes_never_pass() {
        let d = destinations(&[]);
        assert!(refusal(&d, "http://public.test/").contains("http goes only"));
        for url in [
            "ftp://public.test/",
            "file:///etc/passwd",
            "public.test",
            "https://u:p@public.test/",
        ] {
            refusal(&d, url);
        }
        let d = destinations(&["public.test"]);
        accepted(&d, "http://public.test/");
    }

    #[test]
    fn the_allow_list_admits_hosts_addresses_and_networks_and_nothing_beside() {
        let d = destinations(&["127.0.0.1", "10.0.0.0/8", "metadata.test"]);
        let addrs = accepted(&d, "http://127.0.0.1:9000/x");
        assert_eq!(addrs, ["127.0.0.1:9000".parse::<SocketAddr>().unwrap()]);
        accepted(&d, "https://intranet.test/");
        accepted(&d, "https://metadata.test/");
        assert!(refusal(&d, "http://127.0.0.2:9000/").contains("loopback"));
        assert!(refusal(&d, "https://router.test/").contains("private"));
        assert!(refusal(&d, "https://nowhere.test/").contains("does not resolve"));
    }

    #[test]
    fn allow_entries_parse() {
        assert!("10.0.0.0/33".parse::<Allowed>().is_err());
        assert!("a b".parse::<Allowed>().is_err());
        assert!("host/8".parse::<Allowed>().is_err());
        assert_eq!(
            "[::1]".parse::<Allowed>().unwrap(),
            Allowed::Net {
                addr: "::1".parse().unwrap(),
                prefix: 128
            }
        );
        assert_eq!(
            "Hooks.Example".parse::<Allowed>().unwrap(),
            Allowed::Host("hooks.example".into())
        );
    }
}
