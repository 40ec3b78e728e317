"""Fitted count tables of the version-6 codec's prior set 1, 'street' (generated: do not edit).

Written by ``benchmarks/fit_codec_priors.py --version 6`` from merged S2Gs of 2790 frames: renders of
campus-small worlds with seeds 101, 202, 303 (all sessions, every 5 m) with the
car-forward rig at the Cityscapes aspect and field of view (--rig car-forward --size 256x128 --focal 283),
camera height and pitch: the rig's.
No street scene and no Cityscapes image is among them.
Set 0 ("campus") is version 4's tables (:mod:`s3g.codec_priors_v4`).
``COUNTS``: table name -> flat counts, C order, shaped
``s3g.codec_context_v4.TABLES[name]`` (context..., symbol), stored as base85 of zlib of LEB128 varints
(zeros before each nonzero count and the count, then the trailing zeros).
Changing any number changes the byte format of codec version 6. The evaluation data of
``benchmarks/bench_graph.py`` (world seed ``HELD_OUT_SEED``, the real Cityscapes frame, street seed 0)
is not among them, nor is the validation data (world seeds 777 and 888).
"""

import base64
import zlib

__all__ = ["COUNTS"]


def _unpack(text: str) -> list[int]:
    words, x, shift = [], 0, 0
    for byte in zlib.decompress(base64.b85decode(text)):
        x |= (byte & 0x7F) << shift
        shift += 7
        if not byte & 0x80:
            words.append(x)
            x = shift = 0
    out: list[int] = []
    for k in range(0, len(words) - 1, 2):
        out += [0] * words[k] + [words[k + 1]]
    return out + [0] * words[-1]


COUNTS: dict[str, list[int]] = {
    "count": _unpack(
        "c-kF{p$<S`6h_azOb`Srf7VDw5p0qPnukzGss|7yS@4$b?0jcmI$p$vBd4Gtv#%)`spuG(jKw&G``;tH!X+HS&dN+nZ;>M<Aw=;BOhrYJ_yb"
        "a73j_"
    ),
    "category": _unpack(
        "c-kdZTZmOv82-NhUwiL!n{%5p_gl^|Gmdj<9LLbn)HG8wO7en%M3hlvMUZ3^MuwF|rB5YhB;`|d(V|`?Fp?<B9(t%uA&7|32n>1(t#6$;oXb"
        "9Yt$%(0clkH+=tnz>K8Tf=#fZ0J5MAgc*+2_AQDz2W2xZ)gJo{15>I6$sU>V~`=+IIOr9t=KB_6}Wz8ilL=ZKf+qu7A=iM4c&U=(+t#u7JS0"
        "q#bHooGc53=5I5O=XQi#SDE}8E+9sh=;t6tHf!;2lRIA#&g6LBigWBwHB}-D66#pDb=lDBPMjc4pl*0FYu=NLEt7cVhYz|zynSapA&Pcy92L"
        "KC5$Z?#$pt8Fi}NCOEV@a6ja9bt0-XfY%Ad*7Olpj>f6wbyp@`eo9_wMyK&fXinz>B#A+nLFy@t^BZh$MFzzon*5DW7J^FqM`axnt^WgcI#v"
        "J;XisE6>+ag%59x@Rhdx&rMka_CZiV?I4LPxChBe71qR^ngcYr`7WRqa0fPJC;a$5HLSR<FGhvMjcPU>C$-HQRz5z97a`=m{*tZ^Q#Wg$u-f"
        "$38OQ5?nQ$Gu*>2q}Yz5hVM;`&7h7x+>T>JE4xLPi>$I4Mzdj^T?)H&-X2tZ5|82p)l}d-mBjNz7xT<x61R!(f}kX7u>iL`A_;0R<)r0Vj#m"
        "sWxS~M_OIkIcU#7!yLL+rdYx`Jd>VbB_RN!^PdM_{s^JHum+q8GBA7yM~9WIhJPU8|I?pLYPTV%PL@eDC5t`m839?nqC@0V~LQuzQ;6O0zzF"
        "Ppc@1cpT^@l6zKLPV1v5f9>!Y$_LR#~*UM<84ZfSzIB`x|GSQ!pg|%@gS-fNr7Q`^N?J`nmEj>pH|5+rNRxwE^|H~V@l$XSX+i?4F_GOWsci"
        "$!f_zMlUyzW_Tq}+=PWAqICf!YOvcNZpi=06b*bJBwLXZ*;du+DhHpX#Ge1iK7)Ot9ih`Vp228nBari`yv4g{s=XgXD+wT&lqF73$z`~|REk"
        "Zl8DkRcJR!l*U3ArXFK+M<0dQ49VvGF^R+MsAtMy#G%KRuZAv~DZ2z&UefV&Rm>fH&}!7-dhB^M<c*g>L9I6Jf34Q&ZY!MU6(ntl-tOa7uS3"
        "n=vQ}MLTj#g-_Zm!LC6f!PNWz)2Wozup*-H?%3KgR5eW0ydu~sn!E6b+HVsL9g=oNW3DdJvM7zV=g@93eTGyb^~i=&Jb0S|d%{rn-dOTYlZ#"
        "TNVK?3(7Hb$~YGhWIJ@S4{xH2KgYvkP^Y;8?cbE!U)Af_@6ivbxUa##}QLyCV4Ri=AmnzUI2(wt7F|8x5A#o8N`hf0i$bdf4)Q=gK$uPE#mw"
        "TUBEO4+bfN-Jh8QhB#j6{Ex3WsBsruA@KlDwj@au<5%vrt&t#nJ5YVA;0t;v=;We<1_L*RT4XY27Z`ZZy`c0L};uwXKrTE0H!uG!5CI~qEKZ"
        "LhoHI1E}HsYl4!FU1F5`PXpYsyIs{q5Bg;o~36%&aS<t?U{9I7An$~q=3Hp`U>1KRp(9omm7VS(#gTmCRr$~r&<YQ*FyNWm~W5z>t7kkldCX"
        "Cgsy6@2@MU9g<R49*4M6JCt!G>>+W3bW`OG<N7*vZ2T9jsI|q10}R1Xyj6^*T3(BFjCo)p#`Hd=Su7$+@HfrgQVy%fAyR7IIZX1WJ(sOJtgR"
        "n-!`&#?Z_BXnfc>7IBY|{UGL(2Ghhm28vTc8JT`VeM$0ti~@G537KHC^^3{7cryB7T2JneGhS}!X!#2-7Ws7Uv|mi|Q-bq3+(@7K4*|BQsQ"
    ),
    "bearing": _unpack(
        "c-kdYTZola7+q_Bd++~T{&VJb&Y4T2(_D0H8p|1{(Z-xoYQO@sw3MQHD9da>Y6vM1yF#el9wO+WL6W8-e6Su$oTBLRpoP%|K`IKOUc{gvsh8"
        "G1vS0qocUj+B>)SXT@Mn(ExEU`K6Icq5l4Yo(sN+#J797qHCmDM&hV5ua2@MPMXhA?JPZ{$*ZbunEI<z8FeiaV=sHsY|K%2#LgpZx*Q29|bu"
        "+$<5!`-Rpu9&Gpn>kd_6>G?qcO_P!-#l~NjQ5D$F{qU@a#yS?bBAj5pk}5T6-?rJ;t-=#nf7U}dOhG22hK-4fIeJ-sKn1H;J4sKVhh$<uZmT"
        "%41*||BV#Gydo^f)cFnsH_u?S26<1?S9SZt<i3(Msf&Ot!;ha})2kLgv;Tz(6!yR}SyRApi8|Xq^u?&YO2BKbb1e;O0W%!QxkXS8tQc(pQbC"
        "`-zJew7SsMf?)wkh#EjRQ=yKW0JybL_);hes9M3R*4+_BZJdwh7y?2M^){;z?Rjd=yjZUx_&};$YJ(aFF&zaJ5Tc$nYsKgzE&d%`P}qnUk`("
        "0SmNIRgAa~0~m@fwBj_e7zDK&x7q}5!=jU5J22P8I)LS(rIycP6~6Qs7p{Bk0`U}aD&T!$Cw`~32>F11R&iDSRwBgoXd3Y$4D0PbhkuD5Qd~"
        "*m9nJ8W;i$zs)w8a_^E9Ch6)ag|46hIe9R9jUKp8J7CE!~hR|w3ERTQ~XWlXYOE2kY1ex{s{oRyH6JErOmPh@eW=D)tn(-+v!9@3(GV1Hz87"
        "Fpi`FG~d+u_U0RTdooB$6XSxtj{Kma})w&8JqA<vhn58%DUBYov7W2EoNGdB%8?xGgyO<iC+DhceWol;_YO{SsbT~K-H><lis`lvLf_}jG}Z"
        "~j~R@J1LIz?G3mT!APP<{gkw^+s5NzZ8x+NLPu{K;+gz}mtuFN^n$|)l+%*xlPA(ocBAr=@x7Agw!isBYa3x(F>Tx571)L<7XlJx6t@3pp3j"
        "sA%yx4Za4-4=LmHo$~(CIj;P_0Xby^?6LfPrr3%S@XviPfDR>6m>@(env$4R&F=ky=EbB=5v!5bl+cWhdI2a}mX=#lYNo&*rqg>SLMmJFCG^"
        "Vj)+kzO-o#9XfPT6t(i|urKCxc~MCXByu|}G%uPdk@Spi2xgL|MGVztAEHnD5_QJq{6``g_So9QveANqAqZ$ydpV(rn2DUKDT6{Aq)|;X3?T"
        "E~vC@%RDvtK7$61dP6i=O4qSeD!5hr|7ejINwr_}L@PCMf8ro%ZWyiqsaVZ#~2)0svoVNKqr?Gqp27sI;_e-j%NH)y{FoOJjp;AiT7Szx_gw"
        "_(vm8^KLddA$Z+WW84{%FT7~cHHEqvxa%itUF5yU20Gan=zsb`86tV!_fcJ0GW;"
    ),
    "range": _unpack(
        "c-jq+O)G?97=_O{&-=XIdCf=WL(G(tMwE>*H9x?D-IPC|WT9Bh+Co`q7Gx!g#Uu+KMWhjBGbyA-S=g{)<6|)vtXPbvdv)rZx~>}`rm!5a2df"
        "s(#CCu;VhHyh8iK_v5)h{G721Zeub$oYQfI_#$Pn)VlbEByug@}`43~(@n94c|HK3=sa%%d?2-XZ<0#0H*iX<l7h1ekWETT9kP7G4G6E+j*L"
        "LT!hpqfL*g&2JF;Wp*^Su8k=EG}~Crl*?pNmZx=sU=-`s#`r!HKPxs9UG5mFg>qBqfU*esJdYUp#wc7ZsIt$@K7ZR2%LqXk87%ABX*ItNo`P"
        "Lis{FwJ>QSNHn;oAIEF`J-#X)!Bzw^kJ5cF%R^!az+qyT+z_J@9j$)WaZ29;HL%%;^"
    ),
    "topology": _unpack(
        "c-k#n33yf2wO(uQz0P>2bCa8!kc26a0g`(e?gb1Ai9_O42XG+IDky@r)T(WLzP{=!Y86DQR0~?-gw|SH>s<9YQR}PPYOO;ReJVItTeOPebN2"
        "n~(2p<V4(IH%_Zt57|7-7T*vulPYCem6k*YZ(wvRb{a-T6ZL!N7=L#x(#6vqWOfo|XelZcgL<pF+{d5UXd>T!m++#*J}+oRBJWcoT8doI&=h"
        "{<$18c&9-xq&H1yOL*aVe)BCSfMKz7qD5$bSJ*cTk3O6@3V9Cg26M#5dXvA0vD3tvv8Qpfds-&uqEH+DOw!i`eQ0g)*VjWZe2*Xx*m2$y2wR"
        "%G-lsbZgN8J8C*Ey33jq8*&Z%SyGXg>Vd!6BW|XmKcyu_0UHY&=o`yLcgemV8`qbbiQ;64G$~a5=h}<E(+=yQ*O8;`5i5x8Z691G#X8VP3tG"
        "(Of@o!i|!B!i&GY!2L)=Y+7j(XZd8MDn8`IPApcec<=wp$;#2Ig=#<5iSU#+}7<YB|Jo8$QORm|M*z+$^!#ZY()>iKA;=H^T*wb8N80wJ>v;"
        "C6vK!Mr5Or>jIk9E%LmPn<UmH9z&(|)?rH0N&KAk<#Q`%`gOkYKo+jzC&9B{jqsvwV*LMFWQDhTMU0vkuILnVG`GsIxWpF!-^@u?JlR)ftYh"
        "x?C~&zRj%{qIQL+hR?q!*QV6eFJTBdpA?4^dV%nWg-XiV69Gz5Ntptu%mpiA+L;A%r3F<oKk-^|^HE;jTfQ+JMOZ(Lvy27@j@{HZI9P!sVpY"
        "?nyP-A1x_PMOT&L|R7?y0(^uT~4CHuqls|3ygS`!{Nt2#PpC&S5qQem_W_tT@h687?-7%N+cLea<vgTo=nAwjYIMUfr7>CQGwSrOeWjk3oWB"
        "V5!05Pox*FZU5@3vZ^J=yv;xzdPaX{*SUg#d>AE|O>o=>7&M7a^l1QAG$|M<H!eVL#36=*HBbTzAwwx=CZ0#LB-)HULecoc0vbfKUJZS7PSG"
        "Vp?M<0Z>7UIGn9o+7VLog#+%pd}#Ln;~hyP^BoeVU^i91L&Vg)A_mi5?dEF}sxkoo$f2nK&!<35J)K1U0pVz<ZNuZVhfxx096TiFLdlM&^E@"
        "F*P``;FE372oeXj68CH)UFpF_*GZaX?4A<3hucdqRiLKBlx#afx5CmW6E(mx+`$!3erNRJ0=0Bo`LmJjUc49+z0Xmp-HN%>c>QK0^KuJo;b)"
        "2M??kGMaxlyzp=8%_AnQVTxM|aJe#)5-jD>~U;LyN%8G`_rmU^o$2W~SduGkZ(k;ER1|M9L<F=HWKciB4LPYrvh6ESGb1j<u^1d+x_;nM+Tz"
        "eV6<49Q3{1xLa27<Q~Uq%P*)MlJ45LyvPe@-GR<lw;iTU$`W%7vK{6Jp@CmeS;~+(74WKxNh^jSD3>W#%9?zSs9NUGyH}vNXrub7zn}k|Csl"
        "*>kS|AvW3x>;Zvr913KPhYMiuDXW0R`%(fH=9$@Nl7h5_N7~<S)EN(trxPT_P?^7dlo@EK<bjru3NhVNKvoWHu+2Ve;-Lzv#KN0#1*S?E{zn"
        "ZD9?0{~^NE^nMbvv#1wxu?*T}Do4WA9-0!>Sxf+}?y?cTT-5gU{QHTx4;<XO6wPtn+!R4W&r@x;1au)~#4b@~Dq%$3AnQl?gp+)R}Qc4oZ?o"
        "BYpGDYKL6Qm__ELNaN)Te$=njZDI~(DOMZh$0nXG*K^V`h>>~>icErw8xx*i$5U^%+|cLA81}-$<Xr|tx$|sW-Mh)YZ|f%{=klROrd21&M>Z"
        "ZWf99ll5EY>6%k0?7m_+91kaLePH}x3|R^eP2$XMo4iwRf%+hAICw{#72U^hDMLnONu=WsnpWMN*89X2Bf*L(f?iODt|x!Tl=$)u6eC{pSxu"
        "3DLjM;w*d!9-TV`*@T68p|&70>cJ@0JtO>VMKNgKPCLE=6XxgF@o`35{|se^)QKW$66!*7vh$M@+T8dk)N5w&2=z{yn}QUEFl)@TNud!!~BZ"
        "ajoeW;tKjMUIwbJn@>j0HWUKm|<g50x$cV!tWJi>d=pkS0tPGii&$h@|vbID(fi44^gxqUOJUMJYJm--kEeK@<O-{%lj`$P9Tj1HV5#dAT5^"
        "K2G&fuuW%AgG4d-DQZIfM7I|HfZ?)SpNNL~nt3EpBN?to{$`11ea%3?pFY0RfJu!g`wpnmL-N<9=#rx7yb+(EcRr5l-iGHIS~@A^Ro~f9`oQ"
        "ZL9sJ++u%vvIYNe0}i8R$#wf6EPvB<xE$9;FEM>?-F8b$3do^%Of1ek9U?)2gAHPm#sO3&_b@)_#=6`}EZ%L+05ZQtXW<o7bD@*EZVzqMX^k"
        "wJek+@d{62(tO=1o)!=~MvTb1l!pEQ+&!Gr2R1j+0Gx>~%<%B+RXJ>}@-sFnwRvhEC~YjNW>%yV!Fp603+X)g*IVSvhkqG&vjBttH*l`foP;"
        "BlHxiT$cT8!a8y<>XY{`;h^3O+nE-$DzCi@X(zR{mGy#+T0A920zLx7??2)D?x%luCW|P->S7GIU3WRliZW+fmY>F@iSmr?MY_nlLmU&)j&&"
        "Pc<=WCz08UKD*FKZh*0Y+OiEdd8H6o(I7*2rQZwSl0XdZ+<>ojn=3c{zeV|Acx}UoQq4a^_F1tCz4Ht1ZpmBx*zS+_2LWmUuFwa!5LzyEU;)"
        "N{W0O1ht0N6KA&%-=zA--nb&y!6)=k4}ZjI@T4usO`-*u2sSK17DO9cDR;c~S0u<A6|&a1xdcXdb_4Uot~lS&&X)TK@f%1^~OGF~H5EskI<v"
        "`&m{iXN1Q*kcwEqF`_;oC5UWpAyUgj&BlF6w1DNXlsB2nw304taj-e~5gdqmD6Wgz7P5QHqw%#PlcOm<m+d!wgxVO?M;}wL5&YzOC|}^YER*"
        "CF_!|kq(gAOEkSW+-8(s{XU{+v%u*{-E>um`f@FC}<hCFMQ-Epa(=>2P1J_PHPUKv#!MJzox)vN~=Hi3&bVy(&&@o7&WIpI%z7JoU{A_<o%@"
        "5G8L1?jAcc+<=|0m`kBV3Z3odj<cmC(=~cbP14VEph^`K2&)JEL_Fvb=>AiIzaU>chL1-YBi_Q1x&N)dtJ=NBq(?fGfgoEqQw54sV#7n!0Eo"
        "3Oy8o2c1w&sUrEU48W)og{4Z(TPrqGU$~s$*Vk%+s83`&v5h6AmfS;SoQj~^@(j2opw-;rC<hq?at*O7=P%;>`IXV&k_?51_7i{<#41XQq%4"
        "{|?fxzY__4<5`Awl8&y$OxtKOPJ=RLW`D#FP@|+ZCz5We^R$a@=ZTD*r;Q#lW~qAX^Rphux|Xc%fOU+#r0>a{#e5yfYlPo4shBdkg$lDsw33"
        "PNygW<hm9*gWJnedd@4!ZZsaFx+1T)ztrg4=Fth2^(<FeC1h!oChfcho*3C`SFv2~Z~O#7XND1pW#CY)2K}`k^;Z&jdptrbqGlLwQh~idO2R"
        "7xhPOq)M{D3c?qDjwSz}~E+zNXZ$h7m-p-5(wXUQpReSkYc$$|`=p)XW6aU8>vMMOakW;jCj27N^M=E$pXq8t=?T%IF);A$Wi*hr9yx;;VM%"
        "TzHJ7<%5&QS>|RgeFRb;9{__UkV*z9x_y=%>f-7bkT`~D<OH#h77RuuA_}E=ct7`pw6xa0GL2O6dE=Wt;B<99be?kC~OhIq(b>h8v7AX0(Y#"
        "0F!yvC#%I~Y2S-b5ZiV4yUJjV*Wtoh-j-^~Blu%0=dnIHb<vFxaWdO1#P$Zy5DQm9r2*B{5r3s*N{aC?{7;*D6t(h;OKn4gJdf8CFS&A2r3s"
        "no?KLE8hL}Nx5d^^Nan1<25@)YZoG4CVsj7OAd`4=lr*;gHZCH9Y5UYlFv^W1J%q?`SrfXeM{(gmG0SMepTamI;P&Y<#Z(*1$yBjcWq>Cu)R"
        "<8BAoxr-v25*@87`b9^tdWDD*QC@sFGU101uVO%~6M32GZicWKA8U{uNu3>`g4<#zQY)l-DpS*P#$yE<aJ$0VXpuIX$}hE6UQ(hkIuxl1v3W"
        "NaU=Kx}QO6rlb?hh)$gQ%G@xqsh>+s(ne7UFZnFB-kN|OkJz@?hg0bjr<-i~6)Jml}BCyF;-JIL?hpdP5~26?+1>Pb%3x$OmN?27QJ!TJDZ8"
        "_YpI?@nXP5wss2NmKJFl>v~n;0b#otHb9!uzW<iN-Y=j<@N{!4{E2m!O%=PhD>iGuVp)l???Cqj(c!>8GhN5Y-<iq;^(}w3_Wi>xsCZSd%fk"
        "i_zym(QeZ5ky-^L-E=uQD&@Pzb4UT?{q57sknS576KAca(4(Nwx<u$aRKH!Y+%ebdKFjkpPWjG?2QN(U9E9;jdQjz>q2Sm;Fod*87!E!d7js"
        "gFdsR#9&pYn{1!;GG{0*#1uUK4T)YF@a`_usG+hs{|^#aVK7_b*c3Rkv3jn3I#Cb|+)<5M!kXZgkf(H5CfvKM}Rz<3~(&B7R-11d1hoEt(}?"
        "*hl@4{(Z<Es>pu~O@y2-xvK<e7&Risf6jCiLOwg7&4%y8&N1eB3nWvdI%QW9IF#p&*H8x=pbIViH&)j>1~`Kk<7h5&NX=P6!Zn@YJMwFMoEG"
        "Yz;*QE08hY1xba>QEv3uN5H?+GQ$jTa&k&1@uop=H5Iv=Xu&G#_sql_Z6iTh&Ej~7*vjetXFEFsiC#RcE}g9+=rbS8WDOP`-mj$C^ZEN5qV="
        "S5h@RSc=U0hQ?tLklX%XNSUcV&N#NBz8dLKPjqM$Q%c0>=p#_I&cDUodLIuH>or`verXUp+qsbLLF&qS9qiR1K8z}Jl$(53*-ThMmZ9JN}O4"
        "Mu?Hr|2B8TR&8`#4D|C=u;0a7q1ATi%+(vG%^D1K`H_D+v9<;6M1M6~teZ+O3#kigS2MMJ?;P4jNm6hV7KJcdo(n+>MMO(_$j2RD8cheYcKN"
        "-u2bkheib|va(-~nSNQG^0L9-e6jxr4mZuzk@pTWx^{Ehsw;z=4);RE~L}jhiu~$K}sF<nvZLj{n^vRUS2u!k06K_!0{gbRPq%xRR3};~{Wm"
        "<W8mC3j7aLDMQf~Ta=3dxRnWVDaWDAChv0u`0TCrWO+|kpKK!N5b+9@G6MlL@nuZ6G7#?yORetuEbZXvIYU1Z_jpWi`-Ri!UJEAX0Rr4pp)b"
        "$|Q5G>9P$>xqHY!c{!l&ITe+ek-{@6+TN55h^-u)t^Uvps=9dKjlDf@$AxyTDvJGn{UImrMJUBXX@)cKp;^dT&Zpz~=c;qw&L4@Q}(8qHm!1"
        "l^}hfGmT#T8sls#ncOPD&6m%cLnm8CfQ4K^rIqOW-0EyTAkAhS8NJsy-^~R1Z$brYNxDhJ_+cnh?dce+%#>MK`H%N>=697=uAV4YQvZZj8Xz"
        "2RZ>*6^R#W@QFF!e^t5AUX_(@`$8;KKtZAen1i+-6Rmwx9dDrQXNKx}-6Cs!{L9X=Pp({BAYq_n3_9viP5X=V2i%}9k%FvaDW>G_~8))n(dQ"
        "5mDp9MaDuThYwC~)^E$Txz*AEz}Y<yVska&z8ImM7XfXCUJKY(eCEt>vdpUcdKWmHa5AMlVgTX<O2Mm~suFDM&Yu#vu%HfbvD)>(M|j!0T3z"
        "-r<VI7sO~2*p+ov8p7AX<EZ9dJt}}(FDjEA<^@*M8o5G^6;Kq{N<{!v;2LNU7sUgS+-|{XvT`3xn0Akw$xHZgF?C29D3gDy=MrxRs@XgQLq?"
        "7RU{55oV7hGft3|oXCdCgYrTiJS;69^@3;L_*+AZGnH&CO?ry*q%)0`E4k==6Fk0lRrGeT!0yMDU_VFzXzOPL%N?3Ott3ngh;5=ld?AjPWNm"
        "G3l7{otQx0t=Mb*(J!qTA-vIE)X%`3eXhOA9K-zrcjHqjuNSMGc$Z<$X^r-lR_b7^DN`wqXR{rP<6Arv}+q^S_(ox0pq8@o(AGRjV5*iB5}t"
        "b6)<+giw%anU?2GNLEx8}O&LP^9+KPHIkNN}kirdG!cv7t_B~7%Jb9U~Mp=SMBbjDO+mcIImWZc>6bwlDIi7}<Tc5$nC1posO05WhIhdGVsm"
        "R#fP5XE$!c7~MxZHt<40Iy3rOdR%X;_L&`P(@vBtB*Pg+}&E2riJffX_6x$g3sHBM+un$H$ele+YJj>6trBuzRplH$J3Iyd?!m;Dn1o4efui"
        "zZAqqn<?vHsb1+E<VhjW?B@>tu%p6n+WFjp;CjJpM7<hEEj4X4!0sKaE&sC>jn1*OFJwvu^FB}8{oe)-{Tf305(}ML=j-hx*@BFzMADfwQlR"
        "~kcUaC7C7v=Mx0`r^GK0^(edYMAb_>e|-h2Bgw=2}_6p>Jy!dggqiP6TsYo}gUquG_bv`}-bda50=pd_slX!lgxwLHxze-QDp)GRe9=kt^<#"
        "}YlE0d+FQ`!1^8G}$}$Kxs`oF5Yfbp1J!B!ZwixVr0F<8hE#{TnAh5GK4h3zN)#KaWPF|?s9moy1^$7GgMDu(gzBGAwdRCMByI6&wS>;uuFC"
        "6&Q?uPOnHn%Nb<nl3Qxgv6U{>?v2-+jy)#4%La>{+k^XeCrEVY)Fzsxla<CUc5$;3B8PM134gJp2-6od>?i#m+*+(^8rD-q~V7(`PFTMw^*P"
        "zOfUFL0O?RL8%9_v80UAm(H-emvAbTWvk-<g(s%G(k*#W|#fhI*0wl1R5YLboM?LDP{`v@LQLs1V(VATZB(bQ*nXsJT<a+p~M~eW=Ms1A^Z7"
        "L$Dt@flB58%F<&(`)ddx4!YBQ4}>zC_e_Ws!=T6Vvkcz6gvEmxy~S|WzOAFQ-D3`tJ=Srv+!63w*4`cQdGe-}VZ`D)Mwd6$O+k8sboz0aB4A"
        "tDlLqn92DSrvy^!5KmcF#z`u<fQg?khWh$bMQe(C5TgF-w;GPotbJ>8%~dewYL08Cap|J$MW#oc14vr?DyIc|jCK`xr{9qTUD0~$WR4{5h<#"
        "Dcrflb^=%RNV2TPsbL((LJ->6hxlK!q-9MnCEREfA!>VnJpi&w?cUg=$x<Hf?AZPxh>!deia4da@z=2W)RET@3xm{BNu?61GPx;Ez8HVHufX"
        "kGoXoxN#inr85==AVmKJJac8@~i!-*B-QSIsA407bC^XAZ?|Nxk7nrHthnfk%5}6sW_XkRwX5!mpsTVwI0{sWAVN_N>?dLHq1?n<Aqj;3yMT"
        "s+?7+z|2T5bSLXema^688pTIRN!AY}<nEc=RunE$j`)gA9x(Fee`%*3Exc6t426HY}osq6V2Fe+^vJMorp}dJmKii{Fez|CBkldvIa1^-zF6"
        "H@v~xe;D3w-?X9jC_XTX3I!m=naXd1Seq<Rb4|b$nI*C<O>`8*P7-^*h36@!p%38t4uU<ao4ib|;Rwy-z(CG^4ICzuOGso1B+hDO08Jm8Q2W"
        "ee+f2G~fJ!3T3+*M_*C=zr9@+Jf-(J$K4Nv~Ovl)GZ-KqKHPx?NvS6D7-|IpnGGZrKR-Ut{H2p}VySpI=@t(%QDBTqX3_PT(})ksR~d{K6($"
        "r!2r+X10a)YjlS-`fhePuHgYru}%9MM$SY<wszvh<>Ja==I(4yh|-5(PpqQ_j@>_u!M3?TV8Jgmna9&ABnf#PL_4ZkIKQaN%zqZf$%H1@_9D"
        "ZV0hAdEVo8KXL}V#6pg9|WFF?S89?UL!QPW_XbfI~8yuujv3J^8<ry{svK$hC=p2P2kZ#R%yRAaoI643yzGCP(E=;2w2ti(8(o(mo!c9z*qX"
        "@%vQ(OSL&S9x?XrHt+onSrgZN|IrBXrKzeb;?cVfK_k2<}CkOZEk8`Q{k%>--H|tCFZ-j)3HXz9}M8bj{wPIb?_I!A`z`QT#q+7h7non9afo"
        "c<#fNLd^Dh&8k%;niaijPzBzNXiDMVp%cq;BaDry9wwWCcTo%MbrZZ?h{*Lb?3S~4G2a7%Zxdk4M&_lV1?ElXa8xa7Wi^U&-K~QEo8e4*q>-"
        "N>b?xUKpK0;Iv=xy2AdqGRIjt)=-wab<t%<@yj<SoUQ!cH}JaVvV&BQIt%Ck(nfOx?o6Qf8L(nKho2KhQQ*Txb)kdXX>nd@X2#V@6Cg*Ye42"
        "#6-e_aa`5T2V7AK-j?D+`X0#tLT2hQjkoMUC3YH%aaf|wVZCJj!dh&#h?~iY<_}*1XG;D^0rVRIv2k!WecFR{l2`-a*Kz^?En<SI^KT780qw"
        "SoWz$~e$Yg9UU5L(TV+Cts=Um|L2|FD1~Pe7Uyw4+prU~0Yf~9C6AIBvLE~2U{4Y~@ggwhL7tpwZ-$!mXvFl~+il%)EU{>oG;eQ$}ZyxAb&J"
        "?Hv#IUoI0VrenVTCw7-tiUKL|}LY4VY$BV(6(8!3K3p!-f&(t!jzPN6<y)McwcK$UBN>fb)dh4>X&JAx<FIEBt4Mbo<!EZPxGrQWB-pyn!Oi"
        "w#*5V-R{E=S-Xb$W(N?{O;X4sEOhURZVd{uLVzXF$7Ten@*}3pxpEMmw^31Eo3O}|3i8~=VCf2f@WB?Vjf(MLUPi{IeGiC+^^m0BL)1@_`#H"
        "`i`(1Bw%T_S0qqUx_G4hGK{RAFCZUN<N8~`|XNs6(*%5amVCJB>q15MP77`T_aizqo)WvJ%fEz@r~dNZQC8r*#)x+PoK#`K{!hVz(9^OGE0#"
        "~^Qs6SITOu){D`QNn!<VoojBogNgi_&pA~g<oTBY-Q3`fQbUy4b#X&0JZfiki4!6=b4yhcZ0gQciJd+Z|+7jqX#X0W!(9B`k5)rrq_Ua%5W?"
        "S)3PQxR?~i!Nn|=osV8AZD<Xtje<;_LG3e-A6khPY*rfew`x)~Q-k!?d;qm!aOgnUl(m4DYRQ40F$s5khE7I-|ALnDex((p<stg;af;be~3*"
        "Q__%IC@9Vg{Vx)>FYn=Zi~sje3*<X&iYF$*N!?GC>x#xrK&I0A*UHX*nO?hIIHGJkqYU+Q2=GoVhAXR|Ry2Ph&cxRHEEza35->S?z-l!Wv<)"
        "R_H}UE&b5^JV(#@1j@Eg4goX@%%!~&UCusvNL8D-`MS4Jq>zIdQM%_7fK+8U25&Y9TRGJno|AaGD9Q)mJ&6An_VWO(d3&M2ek>~C;lth@xed"
        "#uAgoiD`;@h#31OADgJw3X5gZ?!qc#j)oMMp{dr*K{YH2q@sirn+r6WuOYBNG1-GuXL?i`3b`>g7{A@G9HMhN&@ye^LsL1wMTC&7fjZbWr?7"
        "?~2RRG&3c(L9;aweL+6a{K6+3Cg{q70U7+_OL{c_vq1xyS1m`pzEh`lUs1FM%U*$nHIoFsGD@E)+gc9UGQ+%W98fFmf`(+Oi6bS$AY1NPR>c"
        ">Iwj7h+28bG>Gy>__!3|b%YGptz??yaK4Y71rkX`SjX{jv!B3{5prx*f+m4hlfVXoD9gVUCbc=o6khl<}*h3y=s3|?%1&gGdwMvH<Lh42QZb"
        "e;pH~GN&4hXU%f!sqhUcq6XLQL7WnFm2p7iAR7m*cU6JYulqTqRvz90OY#5*~uKjB48b6Os=BWC8HUb*F5=^@1n2fiQQ|R6TDq&?y%nc0th3"
        "O?jsDq6h(!LDv^)mjGE8RCQkxgqO?$kuSMEGeI)Gi|lE_w{v<}I%TC=V~lnuQ566^clp(0<zbt^R!>b$TR!9#>!u}F3e@jF6?duX<|ivefX#"
        "(+6R!+_{d)2U7q!S=F`dP_zq6;rn0f+bX|y|`J^!*UcZ}`}jni`k<K=x7bbL)1F3~%>#KF7{0mtSXJ=E7tIpnfH)A^<elF>yu64L@Iyqpdxc"
        "}U;qHDfF&Bf{om-$IaLM9}mMh#R@1U{8#@UeUM+;t=p;AUvJ`8E1NdE+A}obF6LH$>d6kw{x{S@Rgr-JJRD0B3(SB-T4>v=#+UNLR7fZsI!M"
        "%320TOhF7CzIU9DW6y%WDDrCMI&63}l+Yf*usPPnCnx0`)b9T}X-6sroMcfDS@21h1C<b^YR4eD?8`@aBI^=W_EW;o-n-PzdCfOfw(1J7>M="
        "*q!!!<Hx9b4H;KDTR7Si%ilK+cH0mT3|4xTCijW;_7Nc?#^f#vm!XX&Rl5#6Cq8#!H6oFgXL(SVRR@0>}ykZZy<whiC&&huKSZs{xzdhH-my"
        "{D7*1d3+U;FMu8;6ug4j1+aLXp|;k%$D^3kUh6oL{dq5YjqoNn%&$dRl$7_FuHcID@kLn2fi%Tkq^HUXT(tK`W!d1USUE!0*ticN|D2)rHvU"
        "7jK(2IOeoaq{hHzi7*q7Za+Ox0G3ipVi*WvlzEKD+$;s^=p3d*g#j9iqKP2G>?<w!S3TwC)KJGKam?gAG;%O;hHGK+MV!D@9Ym`wJZAkYT*H"
        "`VX+<u~rHq3Lf^7MDr;t`_34QRNBb1!REV<4_Jm5E3z)bxY?I+PBNOS+MmxD&Kwp(!0{5wx9_{zfmL5e230AbYn>Oc)1*EN*_(Zm|AyKbx{K"
        "fO%nn$#=Na8x5#(xD6-ofUxqWi*s-9h04|$Y3fhX2x$yU~_Me7k(Cb1;Z;9Wtwx8dIErJZZcM?=#JLY(eqZ%-PL*0Nzvc_zG#vc5ADrYW+t&"
        "IIT|HarX!hgzN2)bYfl&5&@UacMR_p;DWY~?iM(Qn|0Xn#7wePU^oNo?FC_HO~h!rowd>}0`M`KM3gDnDm=Q@43kj$LS}yWo-B7#eBPoWGyt"
        "hRhkC0o=SBnu1&6IUuwQ7(%S7XiyU$OZ#abwt>$GJdo~&BpBf<cr`$;cAu(-ww<R+pS6Dv^fd3nYKR#4isKycd6y(J)Jm0FBTd!KPXZsEr)&"
        "bibvjk)gkCK#Lnv?|HRf8<EoFBlhUuaU^bF^C)ui_Yk#;7UX|uM8GD9oqBmmeVT7p?MV?36F;i-Men{fzkAD0(44~PEGINjYfyo&4DTLX5p>"
        "9mSXkA=*QwPfTLY6;8Md{xv7Sx%w$^fhL5MSvW1!1L8MW%pR?4O;%StJS(dr+m4ggE5IZ74^{MqTL}6tfKZqp|7pn@6|&+j0MK4+d8jBp0rn"
        ";Zr8jPWn}qp;Bq}3(M&-PB92jEjL-8>#KzH4rV%OpGp1j1+GPdYCVX#XIkI`}@K<(4!9G52KrNlDcAslI`4{HbG0TCJujp>tEVx>C=Jug%;+"
        "}wxn~1v_WH|OD(zADE*~VKA)ZL^aWFrXdTah+Avx&FUkCW=WHq!G%F5v-_YMbY|auOBYr$S$Hv<F>g+*XfX16!adcMLt`bW`}UQ1KK*qlOw6"
        "8ES$UnWhAMV2Zr!lSWG4C(5AiPG}(pS?bOby4J#nnHxhb;?0`fMZ4fCwe#gIhzK{+OZg$3@y~z{mwL*YLeZWLJl+6Ld%G|a-*>k-I#=i;Lr-"
        "w;SOs2S<FkgoLEodkU>tpeBXf?WmmTu_kDL>lz|n6)#uUA2s2@gP^Ag2j8Mih<XlS2iV%~8$N6#ug<P%{0V&q%zp=qm{&3YgF={D3v3_dMA="
        "<+wKVyKZib5Tl=?G4(4huXjbbpsQ85rio)X``Ie6QmIZ2OWhVy(^E$UVs#>z|Xv$f!*FCVJqlDbDT$U-#hW(2<NUgv<$VhkMeN{ob38th|*K"
        "hHdi*%6QqtNB*B1@8x>JSDnQbJd|U;!<0_HV^)Mp2MIRWX@qZ=m$rso{82)Cu-SK_C^H*%&8tW1-v3J$nw##i?&nMH9<UAYIZGs>?&)Q+p7I"
        "vOio2qg1=rUJmru8mK68RYXv;i7oh$chQmJ_Imk4<{$d<VFY_g6RlCJU{T*d)2eT7WBXEj?ML8&)m=9bnHi(YNvW9yvq(sG!U~Y*xO~C^?)^"
        "FQ@o%zD>f|m(R?PjSh#5OZRx%sRE{=hl5+O<ZJO&9LX=!9w1{7?h|RrDKUYdJJaV`=4uGcHg2{LFfXq965k%#p<LAgX1XYWF`Hcjt>k2K;(r"
        "m^0f@6IM2O2L@<7NNd5T=X)r{<Y&&j45!(}K3dUTybie8Qc^A@gF%Ti7c?jscM2in?E%q7BP#^0g}AASV#r*H&%0+vz@r8S9Oi;6Pkk0<f3I"
        "8)J{X%Jf78M7*e@`)xIZ%_`dgX#83L$y`=#XK=FuS7Y{;-d_}Ku>NV=sa<;ZVY+kYXx`WSEtKlWqz+kC27CoWUi@<VNkC+X!3zbE<>}aT@UG"
        "@M$!rx6Cvp*65R{prgJIxG0&6Zp_C_)dpU~uJJ#bZ{9dHHRN8OV1{`n-gK^}+o+C8%)yS9T>S7te^oy@W%j9N$_he7T1N=D94cvp^*<F*YP7"
        "F{db~b+y!BBWy>kY9gydG}UZUq*$5Xdx>lf3stWb1+WJO7Zulj1ukN77Qw$qXRZ{z>*pe3q*gpsL+#QLFrl{}~v(ZHxmwCpoMKP}G`*g$}B9"
        "V%6bU1wBW=9ajbb?&`s^*2Ikhb=*8?Woor41<(nJo$plhR*h=D=R>1q#shPh41CYu8Kfb<g6p!PP&c;(fy}}ON8>^Hky1U5`JWNOC-e3vtmn"
        "hD6~<|O2b5M8${+Py(}PTt-R(l(C_K$HqhOu}J9lZM03ftoG|(+4Rv%`$209{INE7s^NWRcWL4hw1cOI=V9Xz-}q5F{_{ZkJ)4=mZ&7Dxflo"
        "yXj558#Wq&vFx9)WZm_-3Ae^XFO3>%v(r4m(kLMf`SrZ=GnAQ-q`0MxNl?7R1Q#PZ7sc^a9haJV`<rWDzRYZXTj^QGrXRwV_>GE)UW4ifFu^"
        "oWOm&o;~x%LcUwm?dQLg<z6iCa)q^*spV#@zUVdh^mhW3*-k@Y1Q*c_E!t{uF{(^6tVe^>PU3>2?-|WCQ!5cQX7~pCjvs&ZhjE6uhCH%g}`g"
        "b*CF0&K#h(0vL()1)$nQ~|PMw`l>{DfEkC%+XLVBxE=W{$cgd#i7LYum{pQ)9K^**?EyMP{uJ_%W*l%fgsRV$Z?ydi3z-ThTZy!2WK(JeJm&"
        "$dBw!uXU%i141g92>dgj7=9h!=rJs#(5XlXK&Zi;`bSrZdC#k9ugb`-H{f~UP2j{a0QH0)zzGu^@3w*!_bz0kzxs@uL|vf2d1^p)0V$lSBq+"
        "$!ROrGN3~hI)Gy9|Dy#scO+8NkGc{0GbuK!9&(}>oYImuC&S~OEQoC(}T<!ef`G0{@zYAj<B`GcwN{Az@HG%MD>TRI7)f_wEG&UKIj<oX&=%"
        "C`Ah-$I0r8KAOOI<S}^!~dg4r4v3Z$77WfU7*|MN9y76lKmj&LzRDgXaHBM07ovF0chVv<9N6!G0511AUfO%m;QlTxkvv->@hteex8jNxe4@"
        "Sklch)P*JW5?bf5Vp6VLu03b^dMDI#YMiTv_7Cj$!7*#9U1?;DW*nxR|D=Eb)P@++%C;m$vs?z;>l#K6iHCs1D?ocAyq+@n#O6^N4joV~ts|"
        "UGqsC%F3)<Pkqjc{Drw%e7m2(xjZuCFtl5~<?dk9Ke}Z$MJsTlHk4o{NKVCNc(5v+Mv7Z}``t0X@B3mQM|?8@%RpzWy`*e>M8iCj"
    ),
    "edge": _unpack(
        "c-lRg36NZ8amTyAcg(yuGdr`#%<k+ht#-AmYsKo8*OstsN!Dp0+sKZw3`VkSeBnwF@Bxv8kqkjLvCCLNIG8xLaRS%|5=bgm#T1akakxnwLIO"
        "pF#Bl-UhzY4w<=6d2(bU^{^S$qN_t*XJfA{z4m`=;IMAF5TODw4b>B>iBO!{S#(aRaROH>|><e6Abt89})GAr+pKDl1X^0LkZRh}oB>7*=@n"
        "p7EXN`tE{8|6vOx5}`5LFLV|Uhb4$lQAHF7vzJyBu5o3pH~}PDJNB?<o!{m^Eb<%sV>%aI<1>zi`*Zu?n1OoXumFgRAUXAXs&IH4GhOzW_YT"
        "lN@NSrcwmzpmL6Hfc%7#WzI*yksk}#8@_Wjh+x0g6Yn8u>QGC9<UMg}Oqp|8-neRjsq~^*(s-`@{6;-*6?_Z_(tH#>u7`Bm@kE`4+FJ%%iD%"
        "MEsGyKjtizDUEeIr@Eo0T8tjmK5~K;=1=9|ZY!kPnZ_BZ{z>Ro)=SBKfh(YeAk0ayF9xsbaLEE0%8F9*~7nk^}P#<!;80VB{@&vpyb}@OGx`"
        "L)jKxr6=)B6pcoz5l#~A!wR*?*05uONv9&jR9tXGknkGc-CNZS&umOb^hEf7+hfN@ll!X?$|`Miw2!qW?tF7**7ws?ejMZ#l}`r?<`*K_A;%"
        "+pdbA-=l;z7RFXC*)_G3X_M|fp{oDFj~$p!eeC8M}A2UBIf&k0RDy7spw=vA}1slOq6F=$ZM$x=CpWA<S44}k!l4_d4=n^qv8_EHojs%65vM"
        "OMhwG9n*UM=e6X6UoOS`EZck@|t4pGXbeTwRQhX4EU$e-1duc-SLoKAji$JccI`8J)!!b0_bN0W`D@sbWHVXJ><YFX^|7S%b{tD;I7Xc4n*x"
        "<D@~i!!+lG;2|<Ntqs(5U4ISJXiGi@e)z%U5^oW^I!NQVU%>5jX9@Z$;%%HE?=rwW`kH>jb_0R@Z9lKtw|0I^@5_|yUhUMP^Ncu!T&d($Hk3"
        "P9Sl@A8_VPrV|LBz6;Mu>Ph?8X+<Rn^jG1?rX|?-z#k5(~6g^fO3Coz(dTOHdhN!g(0+jLIFzQQ5_H)G`zEd*quq*0NpU7L_$zTY2HWAa~E#"
        "bqTVr<=tB_?u8&nS-h^*zfgjEZ;-|E&#Al@a#E1Mj6~*n_4yzV=tCM8>jgL|n5q$=lcqDqg~}>3P?e(UgqBI~`IwniTv^tFI?BQR8fj!q+a+"
        "JpvYvn3QsLvE%>cbno-~YnEs-BZ@;niguMrmcCFv%A8$)T2mE<^y%0Cm8Ihkf(iM4}*koRi8nE&fUvx)X$ozk6*jI)$MnJi=OrVyA5Wte?v-"
        "yYm9a!lhQ6E%1)T6D`>mAD6ASQjX9`_U1z{zc$%hVk*Ov2jh1N$u7YAq(ZOF3>ux8GdctkgVn5Qe<wx<T~Gcp2pyCd9jYN_Gjt&>Z)xik(<M"
        "kBAs@#)QIVwsPDyPHEk*CuE@LH>1E>GgC#~UyRoMQVAn&RpCU1dbC>*iL~3G|zV1|L%K;3y2v}SS(5{i6LmwsX{yo7v4;ao!uwJ=YHW3}nJb"
        "($7>Y<W&k`->&nWiVx9O|z%2K`dX+`qJd95sMEVEF_z-!2cu@aBx?UcU}j6w@!`zOAL1KJ8=va{PB8CjE)6`RSnZI*E6|ZZp#IedZ&nJJlEI"
        "?bWBLg%zTg{cEas@PT-AcB+JPVy)^!hM6TeVhogTAawiq^`q3N=y#NIIz@gh1?ZD3_fnay6eMVFh*)<Id2$?i=hS8L)d0}@D9_Wf9X`E_^nV"
        "`mEy>vg1uIy=5Z3@P7(>c<UX`6V0UBN{rz7<I#Ncz<K$=UkI5<mLoe89hO-ixH60ah+_61p?Lt>#Tm@M1Zqg8iyrmdA$ED3=ccB?YmEDCb$4"
        "Az77i}#(b=ws%r_eT1^wyOUOdLYqpOFB@-l#L8NXsi9cqVjUQ^bX8^Bj%9G!-N2ISn1l0STm#|X<{gir4g)UX){v7yj+e<zXijW5WE>?PT<z"
        "-k@Xdodn5DnTjjS9dzd_b4099(>x>18(8b225i7JSCzqNCT1?*FK#}^W@y^+BOl?tt7Za~mO|)!e<V9n+z5KWcl&#?Lnu>J;B{$NT=6#0TO^"
        "9BGDkJ*go#wKd_UMEz0fLiD%!#U_(x*lSsq=kZ7S=T)jg*weFY6eaLdBc6&FBzydQdkY@8N~|y;T1p(N`jUG15m=sV>WMtDHK6u5s>OHPr0l"
        "W&whyF=mACshY*zs%8T6w#*IS#0|J|7n!$**S@9ryvzHoP>a1kNWILAu*i2q({r&qzCjDM8a_NA-wz<M>~u>1<Xo6rEzJwq_Tr{pxCwWBTji"
        "HYTn@%+$)oU6u0~~TVEUYnz-KT-hFXoWu%(`ERzY7<nY(mcJ{RNs|FW8W*2>|tiQFjPsp>}UrGjRfb{h(l?}pmXaPVT@-QuNyxAIi2$*}cLA"
        "n}Egd?<Kk*{F4}E!H%>CW1E8d2Nv++%>eciZ3B%-Kt}{O;_roeH8s+k{dJc30rkmx6p27T6;pteov{eH;oHkuvTvT4JD@qqPeHr%g+uR|27o"
        "<w^hb{@~KE}?@s7i-@?;go>`~UBCSTj&Qn$yj+@jKI%{;KZ#@+n@I?<c4>Dx}wBAg6FlurdU}XrjwRyB&mgg3^42iwOqXj_EB=U=d7v>lpv7"
        "*Ghru<6rZ(d<u%2<w+F2r}yoQ@dAYnT?xT0Av^pexxYG|+epUGNm@+Oi*2P1>?C6i>3aF~o0>1DRE*Szu8{aRa5x<c~{6L0vQqiTAeSuKpiY"
        "zN&dYzjs1vE74X5Sxsvo7NT;MTtbpvgOH0D+@9xFP;vm-<rvJ6krwS;<S_5&N0ph)O5K~G*!#=6JfYUO#7qzFlMEqUB>CPvVWrl5rJbwffS6"
        "LtrINLnQa@t#rr0bMF^;?dYZKDTl>J9hKZ~ZK*P<Ln=ZG`E7&4i_RWszzC~LZsSiD}YU~RU;7|^Int-F=gU(4z@@!2IWNAleiKi&X(YrNR#x"
        "(-Jy#}#d{d~FiC{W#=Ji0Z*LxhZc%m{;dFUCd)<%n}S3;+n>!)$)-*Q)5XDoUNm&#Fk$*xku%<6|7tEGh~gS|8W5B>otn#k*_N?S<6z4833l"
        "_jLIuf$y8=nRWP*<CoX5FcqiMfFP7!&C1z2Cry1C8HTV+wjLIXC{4DnV)p}pc>=Nr4Mo2{r)r$zoMpWJtETCQ3eIBmc2Y=7uvUl0O$@sD)#g"
        "@x}Fd>HMHidK!P#%<5OY#ldRrE17L`mO^TT##E^S(5)YFb8WoyR41r#<MZF|ESyB?QK>-bIkg_%*@HW!Xl}F9O@;R2X|j%y_%%AS$}{q_Zh4"
        "QFHq+Y8Xl5zM+`MCAP*0oks2kp#iDp)>vho4zwyCQEFC@0y9ace2|YhTNOI>Sq!Z+t&Wq(+SrRm-Ppx8-aCl4??EZ85_N<`xptbB5;{xx@j|"
        "b8!RxfONsFYF1X^MnDSN+H?EWC&&IUX2gs`@HzwEXdq(kD;$ICY71(jC=hJQfmw2h_iqBndZkrR<Tt@8Uy^S6>$FTkm7uEBg0E*=09OHjUu$"
        "i2rV{k_U3tmGUZB{mVp6$Eix&c2JC`XOR|lNIqjRG801@>&AqZ^W_o=|fgG!5Yq$B(z{n>lnsbgS(4g>sa`vqJ8o#E@_;4A14)>@h&ySYq3F"
        "GnR+6GVw-CfFSfbb^7Khbh^ibhZV%StuHl{Y7~jD<_8TBiSiACTYpu>0W8DHB?lzNe(?uxD>6&8i*()Bz+=FP`)i0aLj0G&90a~n!KOc@f3@"
        "Xc-y3r-y_*hO`*4J@ZAK9@KKfMWNpuw3zz$CBC<FXs&siJ#~{gV-?9%)@wlRu?t1BeTm-DdUzl+@&p3_4rfN!{Rlls%~RE_8Llk|%MSGi){-"
        "8}j=)JFd*1w4`26bP_k$;remnX6!$UA<HRkO>AuOYXD_qG8}oQ=_S!<)ZE_f-B!}+yHeksS!N~qXM=nzAaNL)S-@pgryYu3Gp(^1)Xdk1O=="
        "lcb;7nx%qm3!mHb#JgB{mvLG>*!XBk18G(k=r?Abv@Ln=}5?F6}#mpX{I4z`=WvlIpcM8;^_OK47vE)Le?71{MoC@rQMe$uf2Ih7;U($cJaU"
        "JVgXMxg7M!d}0tIQk&&*`H6)>JQ+SQQ|R4CfrI+&=%cqTjS*jSU^k%AkF#w=}1lo%aC_d{@w-)(m-8j2NFkP`6t^4Bk{EDxGyA<6SBFXY|m2"
        "7ofZw|cK)-7%(e50#5uPvd&)2`O-<xyIaQglKAzZQo*HG}<RrA2ZPxz*jcm_H=PiF&aG+h*q#6y)W2o(`WBk%!K}NUtDowNY`#v@J`B68}yQ"
        "yf4Jhc+Hi=_4TsE$TESL^kvvr`LlFZSyLQuz2>OqcOav5z<I9^$UeJ2x;^!NlNaUE{3xLG4ud8Ywo&v}JOKJglA5f>A!Z=`*gd=J@fT6}1x="
        "YnEpyAh&73d#Ot+^XhmgPQz-v*CbT$Q`@vhwz2GYC?(FzEk1|jphlh^-5%Y|);+x#lCqz6&B*uks>mx|<cw^LaL`t1O@-&Wwb@s)Z-WufSg$"
        "(f{hggUj!U~BeW7Fa^8)*uGk#^U0qroq$!f@SIqtM0rOp9`mwi9>TP@cQnWkE<orsvpAS5d2FX(E?sQ`D%-FRt)&m?{sl`jT))~fj>cz!)(z"
        "LEU8MqUbXGUUUIMV;!Fftv|PvVrTnIzYEm<+ZW_`ak4--w>I#6g=N1rveX`c^kL{;@>R4DSxB#jgY8QLsil<vDYVl4*0IN?A%eDi)8+yons7"
        "2R!&0{X%cKBrBgEGsJ3m_pd+@BkULW(&SHu03>He_y(Ae<TjU3*RhoJWa$2-`aZNi-pZPI#&iK^*#;SY#X^93(L#Y6SHz$>Ihtwv;&V^%-uU"
        "UYihHVz$oe*la8q?qKH#Jzj9cFH?H!)eh${e8~8Klke(>>ChXeA&iX#D_l`a9dMq?4o5c0l8myHqq2XARaNN{nbz(GFA))aU8d9mP~ojIfil"
        "%=aK>RP<>_Pc*_*>V3=#*?amKT2j`{en5niivyyN$IhMBZ`3?aV+d-wb&KKAHQ;!}{!8Er@eP$bCkHHFPURlkd~OF2YiX9ot*tmgGeTlovIM"
        "zYc9e^@CUytZy@VQ_cRMjOQL=@aJWTTMK?R0+n@#~A_^kdP$bJ1W"
    ),
    "implied": _unpack("c-rFu000dD4F"),
    "raw": _unpack("c-mtE000930{"),
}
