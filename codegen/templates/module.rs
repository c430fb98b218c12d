{{ banner }}
{%- for line in doc %}
{{ line }}
{%- endfor %}
{%- if !imports.is_empty() %}

{{ imports }}
{%- endif %}
{%- for c in consts %}

{{ c }}
{%- endfor %}
{%- for f in functions %}

{%- for line in f.doc %}
{{ line }}
{%- endfor %}
{%- for line in f.signature %}
{{ line }}
{%- endfor %}
{%- for line in f.lines %}
    {{ line }}
{%- endfor %}
}
{%- endfor %}
