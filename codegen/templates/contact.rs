{{ banner }}
//! chi and chidot of eq. (8)-(13) for each of the contact sets, and a dispatch from a
//! [`ContactSet`] to its functions.
{%- for m in modules %}
pub mod {{ m }};
{%- endfor %}

{{ imports }}
{%- for d in dispatch %}

{%- for line in d.doc %}
{{ line }}
{%- endfor %}
{%- for line in d.signature %}
{{ line }}
{%- endfor %}
{%- for line in d.prologue %}
    {{ line }}
{%- endfor %}
    match set.bits() {
{%- for arm in d.arms %}
        {{ arm }}
{%- endfor %}
        _ => unreachable!("a ContactSet never has bits above its legs"),
    }
}
{%- endfor %}

fn as_array<const N: usize>(s: &[f64]) -> &[f64; N] {
    s.try_into().expect("length is n_ind")
}

fn as_array_mut<const N: usize>(s: &mut [f64]) -> &mut [f64; N] {
    s.try_into().expect("length is n_ind")
}
